#!/usr/bin/env python3
"""Builds the repaired pygamer wheel (what `cmake --build build --target wheel` runs).

    build/venv/tools/bin/python tools/build_wheel.py --source . --output build/wheel \
        --plat manylinux_2_34_x86_64 --python /usr/bin/python3

Run by the tools venv's interpreter (scikit-build-core and auditwheel installed, .ci/setup):
  1. pip wheel --no-build-isolation: scikit-build-core builds in OUTPUT/cmake (incremental) for
     this interpreter, which must be --python (the one the module is built for), and writes the
     linux_x86_64 wheel to OUTPUT/linux;
  2. auditwheel repair --plat PLAT copies the libraries outside the policy into the wheel and
     writes OUTPUT/pygamer-<version>-cp311-cp311-PLAT.whl;
  3. wheel_licences.py adds the copyright files of the Debian packages auditwheel grafted.
Older wheels in OUTPUT and OUTPUT/linux are removed first, so exactly one of each is left.
Prints the repaired wheel's path last. Errors: "build_wheel.py: error: ..." and exit status 1.
"""
import argparse
import glob
import importlib.util
import os
import subprocess
import sys

import cli_exit         # beside this file
import wheel_licences   # beside this file


class WheelError(Exception):
    pass


IDENTITY = "import sys, sysconfig; print(sys.base_prefix, sys.version, sysconfig.get_config_var('EXT_SUFFIX'))"


def check_interpreter(python):
    """The backend's interpreter decides the wheel's tags and the module's ABI: it must be --python
    itself or a venv made from it (same installation, same version, same extension suffix)."""
    try:
        theirs = subprocess.run([python, "-c", IDENTITY], capture_output=True, text=True)
    except OSError as e:        # no such file, not executable
        raise WheelError(f"cannot run {python}: {e.strerror}") from e
    if theirs.returncode != 0:
        raise WheelError(f"cannot run {python}: {theirs.stderr.strip()}")
    ours = subprocess.run([sys.executable, "-c", IDENTITY], capture_output=True, text=True).stdout
    if ours != theirs.stdout:
        raise WheelError(f"{sys.executable} ({ours.strip()}) is not a venv of {python} ({theirs.stdout.strip()}): "
                         f"run this with one (.ci/setup makes build/venv/tools)")
    missing = [m for m in ("scikit_build_core", "auditwheel") if importlib.util.find_spec(m) is None]
    if missing:
        raise WheelError(f"{sys.executable} lacks {', '.join(missing)}: run .ci/setup "
                         "(it installs the '# venv: tools' section of .ci/requirements.txt)")


def remove_old(folder):
    for old in glob.glob(os.path.join(folder, "pygamer-*.whl")):
        os.remove(old)


def run(cmd, env=None):
    print("+", " ".join(cmd), flush=True)
    result = subprocess.run(cmd, env=env)
    if result.returncode != 0:
        raise WheelError(f"{cmd[2]} {cmd[3]} failed (exit {result.returncode}); its output is above")


def only_wheel(folder):
    found = glob.glob(os.path.join(folder, "pygamer-*.whl"))
    if len(found) != 1:
        raise WheelError(f"expected exactly one pygamer-*.whl in {folder}, found {found}")
    return found[0]


def build(source, output, plat):
    linux, cmake_dir = os.path.join(output, "linux"), os.path.join(output, "cmake")
    os.makedirs(linux, exist_ok=True)
    remove_old(output)
    remove_old(linux)
    # Two cores are the norm on the project's machines; a caller may ask for more. auditwheel runs
    # the venv's patchelf (a PyPI package), so the venv's bin folder comes first on PATH.
    env = dict(os.environ, CMAKE_BUILD_PARALLEL_LEVEL=os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2"),
               PATH=os.pathsep.join([os.path.dirname(sys.executable), os.environ.get("PATH", "")]))
    run([sys.executable, "-m", "pip", "wheel", "--no-build-isolation", "--no-deps",
         "--disable-pip-version-check", "--config-settings", f"build-dir={cmake_dir}",
         "-w", linux, source], env=env)
    run([sys.executable, "-m", "auditwheel", "repair", "--plat", plat, "-w", output, only_wheel(linux)], env=env)
    repaired = only_wheel(output)
    try:
        packages = wheel_licences.add_licences(repaired)
    except wheel_licences.LicenceError as e:
        os.remove(repaired)   # a wheel without its licences must not be left for anyone to ship
        raise WheelError(str(e)) from None
    print(f"licences of the grafted Debian packages added: {' '.join(packages)}")
    return repaired


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", required=True, help="the GAMer source folder (has pyproject.toml)")
    parser.add_argument("--output", required=True, help="where the repaired wheel is written")
    parser.add_argument("--plat", required=True, help="auditwheel platform, e.g. manylinux_2_34_x86_64")
    parser.add_argument("--python", required=True, help="the interpreter the module is built for")
    args = parser.parse_args(argv)
    return cli_exit.exit_status("build_wheel.py", WheelError, lambda: check_and_build(args))


def check_and_build(args):
    """Checks --python, builds the wheel and prints its path."""
    check_interpreter(args.python)
    print(build(os.path.abspath(args.source), os.path.abspath(args.output), args.plat))


if __name__ == "__main__":
    sys.exit(main())
