"""The repaired pygamer wheel is self-contained (ctest: wheel.policy; run by the tools venv's
interpreter, which has auditwheel and patchelf). The verdicts are auditwheel's, through
tools/wheel_policy.py; the unrepaired wheel and the build tree's module show that the check fails
where a library would come from the system."""
import glob
import os
import shutil
import subprocess
import sys
import zipfile

import pytest

SOURCE = os.environ["GAMER_SOURCE_DIR"]
WHEEL_DIR = os.environ["GAMER_WHEEL_DIR"]
PLAT = os.environ["GAMER_WHEEL_PLAT"]
sys.path.insert(0, os.path.join(SOURCE, "tools"))
import wheel_licences  # noqa: E402
import wheel_policy  # noqa: E402

# What Debian's build links and the wheel must carry: TetGen, HDF5 (with what it loads), OpenMP.
MUST_TRAVEL = ("libtet", "libhdf5_serial", "libgomp", "libcurl", "libcrypto")


def one(pattern):
    found = glob.glob(pattern)
    assert len(found) == 1, f"expected one {pattern}, found {found} (cmake --build build --target wheel)"
    return found[0]


@pytest.fixture(scope="module")
def repaired():
    return one(os.path.join(WHEEL_DIR, f"pygamer-*-cp311-cp311-{PLAT}.whl"))


def test_repaired_wheel_meets_the_policy_with_no_external_library(repaired):
    assert wheel_policy.check(repaired, PLAT) == []
    report = wheel_policy.show(repaired)
    assert report["external_libs"] == {}
    assert wheel_policy.glibc_of(report["overall_tag"]) <= wheel_policy.glibc_of(PLAT)


def test_the_wheel_carries_tetgen_hdf5_openmp_and_the_licences(repaired):
    with zipfile.ZipFile(repaired) as zf:
        names = zf.namelist()
        dist_info = next(n.split("/")[0] for n in names if n.endswith(".dist-info/METADATA"))
        metadata = zf.read(f"{dist_info}/METADATA").decode()
    libs = [os.path.basename(n) for n in names if n.startswith("pygamer.libs/")]
    for stem in MUST_TRAVEL:
        assert any(lib.startswith(stem + "-") for lib in libs), f"{stem} is not in pygamer.libs: {libs}"
    assert "pygamer/_core.cpython-311-x86_64-linux-gnu.so" in names
    assert "License-Expression: AGPL-3.0-or-later" in metadata
    listed = [line.split(": ", 1)[1] for line in metadata.splitlines() if line.startswith("License-File: ")]
    for licence in ("LICENSE", "docs/licenses/TETGEN-NOTICE.txt", "third-party/libtet1.5.copyright",
                    "third-party/libhdf5-103-1.copyright", "third-party/libgomp1.copyright"):
        assert licence in listed, f"{licence} is not a License-File: {listed}"
    for licence in listed:
        assert f"{dist_info}/licenses/{licence}" in names, f"License-File {licence} is not in the wheel"
    # One copyright file per grafted library's package: as many as auditwheel's SBOM names.
    with zipfile.ZipFile(repaired) as zf:
        packages = wheel_licences.debian_packages(zf.read(f"{dist_info}/sboms/auditwheel.cdx.json"))
    assert len(packages) >= len(MUST_TRAVEL)
    assert sorted(n[len("third-party/"):-len(".copyright")] for n in listed if n.startswith("third-party/")) == packages


def test_the_unrepaired_wheel_fails_naming_the_system_libraries():
    raw = one(os.path.join(WHEEL_DIR, "linux", "pygamer-*-cp311-cp311-linux_x86_64.whl"))
    problems = " ".join(wheel_policy.check(raw, PLAT))
    for stem in MUST_TRAVEL:
        assert f"{stem}.so" in problems, problems


def test_a_module_folder_passes_only_when_its_libraries_lie_beside_it(repaired, tmp_path):
    """The check of a plain .so (an add-on's pygamer/ folder): the repaired wheel's module with its
    libraries moved beside it and RUNPATH $ORIGIN passes; the same folder without them fails."""
    with zipfile.ZipFile(repaired) as zf:
        zf.extractall(tmp_path)
    package, libs = tmp_path / "pygamer", tmp_path / "pygamer.libs"
    core = one(str(package / "_core*.so"))
    for lib in libs.iterdir():
        shutil.copy(lib, package)
    patchelf = shutil.which("patchelf", path=os.path.dirname(sys.executable)) or "patchelf"
    subprocess.run([patchelf, "--set-rpath", "$ORIGIN", core], check=True)
    assert wheel_policy.check(core, PLAT) == []
    for lib in package.glob("libtet*"):
        lib.unlink()
    problems = " ".join(wheel_policy.check(core, PLAT))
    assert "libtet" in problems and "needs libraries from outside the policy" in problems, problems


def test_an_older_policy_than_the_symbols_allow_is_refused(repaired):
    """manylinux_2_17 (CentOS 7's glibc): Debian 12's libraries are far too new for it."""
    problems = wheel_policy.check(repaired, "manylinux_2_17_x86_64")
    assert any("symbol versions need" in p for p in problems), problems


def test_the_command_line_exit_status(repaired):
    tool = os.path.join(SOURCE, "tools", "wheel_policy.py")
    ok = subprocess.run([sys.executable, tool, "--plat", PLAT, repaired], capture_output=True, text=True)
    assert ok.returncode == 0 and f"meets {PLAT}" in ok.stdout, ok.stdout + ok.stderr
    bad = subprocess.run([sys.executable, tool, "--plat", PLAT, repaired + ".missing"], capture_output=True, text=True)
    assert bad.returncode == 1 and "does not exist" in bad.stdout, bad.stdout + bad.stderr
