""".ci/check_imports.py: a module the project imports must come from a package .ci/ installs.

Each case gives the checker a small tree and package lists of its own, so the failure it must
find is known: the h5py gap that once broke the README's test command on a bare machine."""
import json
import os
import pathlib
import re
import subprocess
import sys

import pytest

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CHECK = SOURCE / ".ci" / "check_imports.py"
VENVS = pathlib.Path(os.environ.get("GAMER_BUILD_DIR", SOURCE / "build")) / "venv"
h5py = pytest.importorskip("h5py")


def check(root, packages, requirements=(), records=None, venvs=None):
    (root / "packages.txt").write_text("\n".join(["# Debian", *packages]) + "\n")
    (root / "requirements.txt").write_text("\n".join(["# venv: tools", *requirements]) + "\n")
    args = [sys.executable, str(CHECK), "--root", str(root), "--packages", str(root / "packages.txt"),
            "--requirements", str(root / "requirements.txt"), "--venvs", str(venvs or root / "no-venvs")]
    if records is not None:
        args += ["--records", str(records)]
    return subprocess.run(args, capture_output=True, text=True, timeout=300)


def tree(root, source):
    (root / "tests").mkdir(parents=True)
    (root / "tests" / "test_reader.py").write_text(source)
    return root


def record(folder, suite, modules):
    folder.mkdir(exist_ok=True)
    (folder / f"{suite}.json").write_text(json.dumps({"suite": suite, "modules": modules}))
    return folder


def test_a_direct_import_of_an_unlisted_debian_package_is_named_with_its_file_and_line(tmp_path):
    root = tree(tmp_path, "import os\n\nimport h5py\n")
    r = check(root, ["python3-numpy"])
    assert r.returncode == 1
    # The module's files are in python3-h5py-serial, which the metapackage python3-h5py pulls in.
    assert re.search(r"tests/test_reader.py:3: import h5py: comes from the Debian package "
                     r"python3-h5py(-serial)?, which packages.txt does not list", r.stderr), r.stderr


def test_listing_the_package_or_one_that_depends_on_it_passes(tmp_path):
    root = tree(tmp_path, "import h5py\nimport numpy\n")
    assert check(root, ["python3-h5py", "python3-numpy"]).returncode == 0
    # python3-h5py depends on python3-h5py-serial, which ships the module's files here.
    r = check(root, ["python3-h5py"])
    assert r.returncode == 0, r.stderr
    assert "h5py" in r.stdout and "python3-h5py" in r.stdout


def test_a_module_a_dependency_imported_during_the_tests_is_checked_from_the_record(tmp_path):
    # Nothing in the sources imports h5py; meshio imported it while reading an XDMF file.
    root = tree(tmp_path, "import meshio\n")
    records = record(tmp_path / "records", "python", {"h5py": h5py.__file__})
    r = check(root, ["python3-meshio"], records=records)
    assert r.returncode == 1
    assert "imported during the test suite python: import h5py: comes from the Debian package " in r.stderr, r.stderr
    assert check(root, ["python3-meshio", "python3-h5py"], records=records).returncode == 0


def test_a_file_no_package_ships_is_refused(tmp_path):
    stray = tmp_path / "site" / "ghost.py"
    stray.parent.mkdir()
    stray.write_text("")
    root = tree(tmp_path / "root", "")
    r = check(root, [], records=record(tmp_path / "records", "python", {"ghost": str(stray)}))
    assert r.returncode == 1
    assert f"import ghost: its file {stray} belongs to no Debian package and no pinned PyPI" in r.stderr


@pytest.mark.skipif(not (VENVS / "bpy-4.5").is_dir(), reason="no bpy-4.5 venv (run .ci/setup)")
def test_a_pypi_distribution_must_be_pinned(tmp_path):
    zstd = subprocess.run([str(VENVS / "bpy-4.5" / "bin" / "python"), "-c",
                           "import zstandard; print(zstandard.__file__)"],
                          capture_output=True, text=True, check=True).stdout.strip()
    root = tree(tmp_path / "root", "")
    records = record(tmp_path / "records", "blender.bpy-4.5", {"zstandard": zstd})
    r = check(root, [], ["bpy==4.5.18"], records=records, venvs=VENVS)
    assert r.returncode == 1
    assert "import zstandard: comes from the PyPI package zstandard, which requirements.txt does not list" in r.stderr
    assert check(root, [], ["zstandard==0.26.0"], records=records, venvs=VENVS).returncode == 0
