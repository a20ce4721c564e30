"""Run inside the wheel's venv by run_suite_in_venv.py: installed_suite.py --venv VENV TESTS_DIR

First proves that the package under test is the installed one: pygamer.__file__ lies in VENV,
and the loaded TetGen, HDF5 and OpenMP libraries (read from /proc/self/maps) are the copies in
VENV's pygamer.libs, not Debian's in /usr/lib. Then runs pytest on TESTS_DIR in this process, so
the suite uses exactly that module. Child processes (the examples, Blender batch jobs) get the
venv's site-packages as PYTHONPATH, so they too use the installed package.
"""
import argparse
import importlib.metadata
import os
import sys
import sysconfig

import pytest

BUNDLED = ("libtet", "libhdf5", "libgomp")   # what would otherwise come from Debian's -dev stack

# Tests that cannot run against an installed wheel, and why (skipped with this reason): a file
# name, or a test id within its file.
NOT_FOR_INSTALLED = {
    "test_faq.py::test_quoted_message_is_what_the_code_prints[addon-pygamer-missing]":
        "provokes the add-on's message for a Python without pygamer, and this venv has pygamer installed",
}


def loaded_libraries():
    """{path} of the shared objects mapped into this process."""
    with open("/proc/self/maps") as f:
        return {line.split(None, 5)[5].strip() for line in f if len(line.split(None, 5)) == 6}


def check_installed(venv):
    import pygamer
    venv = os.path.realpath(venv)
    where = os.path.realpath(pygamer.__file__)
    if not where.startswith(venv + os.sep):
        sys.exit(f"installed_suite.py: pygamer was imported from {where}, not from the venv {venv}")
    libs_dir = os.path.join(os.path.dirname(os.path.dirname(where)), "pygamer.libs")
    loaded = loaded_libraries()
    # Every library auditwheel grafted is in use, from the wheel: the module's whole chain
    # (HDF5 -> libcurl -> OpenSSL ...) resolves inside it.
    grafted = sorted(os.listdir(libs_dir)) if os.path.isdir(libs_dir) else []
    unused = [lib for lib in grafted if os.path.join(libs_dir, lib) not in loaded]
    if not grafted or unused:
        sys.exit(f"installed_suite.py: libraries of {libs_dir} not loaded by import pygamer: {unused or 'none there'}")
    for stem in BUNDLED:
        paths = sorted(p for p in loaded if os.path.basename(p).startswith(stem))
        if not paths:
            sys.exit(f"installed_suite.py: no {stem} is loaded after import pygamer")
        outside = [p for p in paths if os.path.dirname(os.path.realpath(p)) != libs_dir]
        if outside:
            sys.exit(f"installed_suite.py: {stem} is loaded from {outside}, not from {libs_dir}")
        print(f"{stem}: {', '.join(paths)}")
    print(f"all {len(grafted)} libraries of pygamer.libs loaded from {libs_dir}")
    # One version fact: the wheel's metadata and the compiled-in version agree.
    installed = importlib.metadata.version("pygamer")
    if installed != pygamer.__version__:
        sys.exit(f"installed_suite.py: the wheel says version {installed}, "
                 f"pygamer.__version__ is {pygamer.__version__}")
    print(f"pygamer {pygamer.__version__} from {where}", flush=True)


class SkipNotForInstalled:
    @staticmethod
    def pytest_collection_modifyitems(items):
        for item in items:
            reason = NOT_FOR_INSTALLED.get(item.path.name) or NOT_FOR_INSTALLED.get(item.nodeid.split("/")[-1])
            if reason:
                item.add_marker(pytest.mark.skip(reason=f"not for an installed wheel: {reason}"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--venv", required=True)
    parser.add_argument("tests")
    args = parser.parse_args()
    check_installed(args.venv)
    os.environ["PYTHONPATH"] = sysconfig.get_paths()["platlib"]
    return pytest.main(["-q", "-rs", "-p", "no:cacheprovider", args.tests], plugins=[SkipNotForInstalled()])


if __name__ == "__main__":
    sys.exit(main())
