"""The module inside both downloads needs nothing from the system beyond the manylinux policy:
(a) auditwheel's own policy check finds no external library in it; (b) it imports and runs
(TetGen, HDF5 output, OpenMP) in a process that cannot see Debian's HDF5, OpenMP, TetGen and
HDF5's compression and network libraries. Both are shown to fail on the module of the build tree,
which links those system libraries."""
import json
import os
import re
import subprocess
import textwrap
import zipfile

import pytest

from conftest import BUILD_DIR, clean_env, venv_tool

SYSTEM_LIBS = "/usr/lib/x86_64-linux-gnu"
# Debian's copies the build links (directly, or through HDF5); the bundled module must not need them.
HIDDEN = ("libhdf5", "libgomp", "libtet", "libcurl", "libsz", "libaec")


def audit_input(module_dir, dist_info_from, path):
    """A wheel for auditwheel made of module_dir's pygamer/ (and pygamer.libs/ if there) and the
    METADATA and WHEEL of the wheel dist_info_from, with a RECORD of these files: auditwheel
    wants a wheel, the legacy zip has none."""
    with zipfile.ZipFile(path, "w") as out, zipfile.ZipFile(dist_info_from) as whl:
        record = []
        for top in ("pygamer", "pygamer.libs"):
            for folder, _, files in os.walk(module_dir / top):
                for name in files:
                    if "__pycache__" not in folder:
                        full = os.path.join(folder, name)
                        record.append(os.path.relpath(full, module_dir))
                        out.write(full, record[-1])
        for n in whl.namelist():
            if n.endswith((".dist-info/METADATA", ".dist-info/WHEEL")):
                record.append(n)
                out.writestr(n, whl.read(n))
        dist_info = record[-1].split("/")[0]
        out.writestr(f"{dist_info}/RECORD", "".join(f"{n},,\n" for n in record))
    return path


def external_libs(wheel_path):
    """auditwheel show's external libraries (for the best policy the wheel meets): {soname: path}."""
    proc = subprocess.run([venv_tool("tools", "auditwheel"), "show", "--json", str(wheel_path)],
                          capture_output=True, text=True, env=clean_env())
    assert proc.returncode == 0, proc.stderr[-2000:]
    report = json.loads(proc.stdout)
    return report["overall_tag"], report["external_libs"]


@pytest.fixture(scope="module")
def extracted(downloads, tmp_path_factory):
    """The legacy zip's add-on folder, and the extension's wheel unpacked as Blender installs it."""
    root = tmp_path_factory.mktemp("extracted")
    with zipfile.ZipFile(downloads.legacy) as zf:
        zf.extractall(root / "legacy")
    with zipfile.ZipFile(downloads.extension) as zf:
        (wheel_name,) = [n for n in zf.namelist() if n.startswith("wheels/")]
        zf.extract(wheel_name, root / "extension")
    site = root / "site-packages"
    with zipfile.ZipFile(root / "extension" / wheel_name) as whl:
        whl.extractall(site)
    for path in site.rglob("*.so*"):       # zipfile drops the mode bits
        path.chmod(0o755)
    return {"legacy": root / "legacy" / "blendgamer", "extension": site,
            "extension_wheel": root / "extension" / wheel_name}


def test_auditwheel_finds_no_external_library_in_either_download(extracted, wheel, tmp_path):
    tag, libs = external_libs(extracted["extension_wheel"])
    assert tag.startswith("manylinux_") and libs == {}, (tag, libs)
    (tmp_path / "legacy").mkdir()
    legacy = audit_input(extracted["legacy"], wheel.path, tmp_path / "legacy" / wheel.name)
    tag, libs = external_libs(legacy)
    assert tag.startswith("manylinux_") and libs == {}, (tag, libs)


def test_the_policy_check_fails_on_the_build_trees_module(wheel, tmp_path):
    build = BUILD_DIR / "python"
    if not (build / "pygamer").is_dir():
        pytest.skip(f"no pygamer build in {build}")
    _, libs = external_libs(audit_input(build, wheel.path, tmp_path / wheel.name))
    assert {"libhdf5_serial.so.103", "libgomp.so.1", "libtet.so.1.5"} <= set(libs), libs


# Hides the system libraries with an empty file bind-mounted over each (in a private mount
# namespace, so nothing outside sees it), proves they are hidden, then runs the command.
HIDE = textwrap.dedent(f"""
    set -e
    for f in {SYSTEM_LIBS}/*; do
      case "$(basename "$f")" in {"|".join(p + "*.so*" for p in HIDDEN)}) mount --bind /dev/null "$f";; esac
    done
    test ! -s {SYSTEM_LIBS}/libhdf5_serial.so.103 && test ! -s {SYSTEM_LIBS}/libgomp.so.1
    exec "$@"
""")

USE_MODULE = textwrap.dedent("""
    import json, os, sys, numpy as np, pygamer
    assert pygamer.__file__.startswith(sys.argv[1]), pygamer.__file__
    V = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    cube = pygamer.SurfaceMesh.from_arrays(V, F, np.full(12, 5, np.int32))
    cube.domain_marker = 1
    mesh, _ = pygamer.tetrahedralize([cube])
    files = pygamer.write_tet(mesh, os.path.join(sys.argv[2], "cube"), formats=("xdmf",))
    loaded = {os.path.basename(line.split()[-1]) for line in open("/proc/self/maps")
              if ".so" in line}
    print("RESULT " + json.dumps({
        "cells": mesh.n_cells, "files": sorted(os.path.basename(f) for f in files),
        "loaded": sorted(n for n in loaded if n.startswith(("libhdf5", "libgomp", "libtet")))}))
""")


def run_hidden(module_root, tmp_path):
    if subprocess.run(["unshare", "--mount", "true"], capture_output=True).returncode != 0:
        pytest.skip("needs unshare --mount (root) to hide the system libraries")
    script = tmp_path / "use_module.py"
    script.write_text(USE_MODULE)
    return subprocess.run(
        ["unshare", "--mount", "--propagation", "private", "sh", "-c", HIDE, "hide",
         "/usr/bin/python3", str(script), str(module_root), str(tmp_path)],
        capture_output=True, text=True, timeout=300, env=clean_env(PYTHONPATH=str(module_root)))


@pytest.mark.parametrize("download", ["legacy", "extension"])
def test_the_bundled_module_runs_without_the_system_libraries(extracted, download, tmp_path):
    proc = run_hidden(extracted[download], tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    result = json.loads(proc.stdout.split("RESULT ", 1)[1])
    assert result["cells"] > 0 and {"cube.xdmf", "cube.h5"} <= set(result["files"])
    # HDF5, OpenMP and TetGen are loaded, as the grafted copies (auditwheel's hashed names).
    assert {n.split("-")[0] for n in result["loaded"]} >= {"libhdf5_serial", "libgomp", "libtet"}
    assert all(re.match(r"lib[\w.]+-[0-9a-f]{8}\.so", n) for n in result["loaded"]), result


def test_hiding_works_the_build_trees_module_fails_to_import(tmp_path):
    build = BUILD_DIR / "python"
    if not (build / "pygamer").is_dir():
        pytest.skip(f"no pygamer build in {build}")
    proc = run_hidden(build, tmp_path)
    assert proc.returncode != 0
    assert "ImportError" in proc.stderr
    assert any(f"{SYSTEM_LIBS}/{p}" in proc.stderr.replace("/lib/x86_64-linux-gnu", SYSTEM_LIBS)
               for p in HIDDEN), proc.stderr[-2000:]
