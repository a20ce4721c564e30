#!/usr/bin/env python3
"""The pygamer test suite against the installed wheel (ctest: wheel.venv).

    /usr/bin/python3 tests/wheel/run_suite_in_venv.py --wheel-dir build/wheel --plat manylinux_2_34_x86_64

Makes a fresh virtual environment in a temporary folder with this interpreter and
--system-site-packages: Debian's runtime Python packages (numpy, pytest, dolfinx, meshio, h5py...)
are visible, the build tree is not (PYTHONPATH and GAMER_BUILD_DIR are removed from the
environment, the working folder is the temporary one). pip installs the one repaired wheel from
--wheel-dir there, offline (numpy, its dependency, comes from Debian). Then installed_suite.py runs
in the venv: it proves that pygamer and the libraries it loads come from the venv, then runs
tests/python on that package. Exit status: the suite's.
"""
import argparse
import glob
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))


def the_wheel(folder, plat):
    found = glob.glob(os.path.join(folder, f"pygamer-*-{plat}.whl"))
    if len(found) != 1:
        sys.exit(f"run_suite_in_venv.py: expected exactly one pygamer-*-{plat}.whl in {folder}, found {found}: "
                 "cmake --build build --target wheel")
    return found[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wheel-dir", required=True)
    parser.add_argument("--plat", required=True)
    args = parser.parse_args()
    wheel = the_wheel(os.path.abspath(args.wheel_dir), args.plat)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "GAMER_BUILD_DIR", "PYTHONHOME")}
    env.setdefault("GAMER_SOURCE_DIR", SOURCE)
    with tempfile.TemporaryDirectory(prefix="pygamer-wheel-") as tmp:
        venv = os.path.join(tmp, "venv")
        subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv], check=True)
        python = os.path.join(venv, "bin", "python")
        subprocess.run([python, "-m", "pip", "install", "--no-index", "--disable-pip-version-check", "-q", wheel],
                       check=True, env=env, cwd=tmp)
        # -I: the venv's interpreter ignores PYTHON* variables and the script's folder on sys.path.
        run = subprocess.run([python, "-I", os.path.join(HERE, "installed_suite.py"), "--venv", venv,
                              os.path.join(SOURCE, "tests", "python")], env=env, cwd=tmp)
        return run.returncode


if __name__ == "__main__":
    sys.exit(main())
