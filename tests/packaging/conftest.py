"""Shared by the packaging tests: the repaired pygamer wheel, the two downloads package_addon.py
makes from it, and the interpreters that can check them.

Run with /usr/bin/python3 (ctest's `packaging` entry sets GAMER_SOURCE_DIR, GAMER_BUILD_DIR and
GAMER_VENV_DIR, and requires the `pygamer_wheel` fixture, which writes BUILD/wheel/)."""
import importlib.util
import os
import pathlib
import subprocess
import sys
import zipfile

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR") or pathlib.Path(__file__).parents[2])
BUILD_DIR = pathlib.Path(os.environ.get("GAMER_BUILD_DIR") or SOURCE_DIR / "build")
VENV_DIR = pathlib.Path(os.environ.get("GAMER_VENV_DIR") or BUILD_DIR / "venv")
SCRIPT = SOURCE_DIR / "package_addon.py"

_spec = importlib.util.spec_from_file_location("package_addon", SCRIPT)
package_addon = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(package_addon)

# Check Topology of grid_check.py's open 3x3 grid of quads: 16 vertices, 18 triangles (9 quads
# split), 12 boundary edges, one component, Euler characteristic 16 - 33 + 18 = 1.
GRID_TOPOLOGY = {"n_vertices": 16, "n_faces": 18, "n_triangulated": 9, "boundary_edges": 12,
                 "components": 1, "euler_characteristic": 1, "closed": False, "manifold": True}


def clean_env(**extra):
    """The environment without anything that could find our build or the user's Blender
    folders instead of what a download installs."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "LD_LIBRARY_PATH") and not k.startswith("BLENDER_USER_")}
    env.update(extra)
    return env


def run_package(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True,
                          text=True, env=clean_env())


def venv_tool(venv, name):
    """An executable of one of the virtual environments .ci/setup makes (skips when absent)."""
    path = VENV_DIR / venv / "bin" / name
    if not path.exists():
        pytest.skip(f"{path} is missing: run .ci/setup (it makes {VENV_DIR}/{venv} from "
                    ".ci/requirements.txt)")
    return path


@pytest.fixture(scope="session")
def wheel():
    """The wheel the pygamer_wheel fixture built (package_addon.py's input)."""
    try:
        return package_addon.read_wheel(package_addon.find_wheel(str(BUILD_DIR)))
    except package_addon.PackageError as exc:
        pytest.skip(f"no repaired pygamer wheel: {exc}")


class Downloads:
    def __init__(self, folder, stdout):
        self.stdout = stdout
        (self.legacy,) = folder.glob("blendgamer-*-py3??.zip")
        (self.extension,) = folder.glob("blendgamer-*-extension.zip")


@pytest.fixture(scope="session")
def downloads(wheel, tmp_path_factory):
    out = tmp_path_factory.mktemp("dist")
    proc = run_package("--build-dir", BUILD_DIR, "--output-dir", out)
    assert proc.returncode == 0, proc.stderr
    return Downloads(out, proc.stdout)


def rewrite_zip(src, dst, change):
    """A copy of zip src as dst, each member's (name, data) passed through change (None drops
    it): the broken variants that show a check can fail."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            kept = change(item.filename, zin.read(item))
            if kept is not None:
                info = zipfile.ZipInfo(kept[0], item.date_time)
                info.external_attr = item.external_attr
                zout.writestr(info, kept[1], zipfile.ZIP_DEFLATED)
    return dst
