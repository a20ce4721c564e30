#!/usr/bin/env python3
"""The pygamer test suite against the installed wheel (ctest: wheel.venv).

    /usr/bin/python3 tests/wheel/run_suite_in_venv.py --wheel-dir build/wheel --plat manylinux_2_34_x86_64

Installs the repaired wheel into a fresh venv (wheel_venv.py: Debian's runtime Python packages
such as numpy, pytest, dolfinx, meshio visible; no PYTHONPATH, no GAMER_BUILD_DIR, the working
folder a temporary one outside the source tree). Then installed_suite.py runs in the venv: it
proves that pygamer and the libraries it loads come from the venv, then runs tests/python on that
package. Exit status: the suite's.
"""
import argparse
import os
import subprocess
import sys

import wheel_venv   # beside this file


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wheel-dir", required=True)
    parser.add_argument("--plat", required=True)
    args = parser.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    with wheel_venv.installed(args.wheel_dir, args.plat) as (venv, python, env, tmp):
        # -I: the venv's interpreter ignores PYTHON* variables and the script's folder on sys.path.
        run = subprocess.run([python, "-I", os.path.join(here, "installed_suite.py"), "--venv", venv,
                              os.path.join(wheel_venv.SOURCE, "tests", "python")], env=env, cwd=tmp)
        return run.returncode


if __name__ == "__main__":
    sys.exit(main())
