#!/usr/bin/env python3
"""The installed wheel works where Debian's TetGen, HDF5 and OpenMP cannot be loaded
(ctest: wheel.no_system_libs; needs root for a private mount namespace).

    /usr/bin/python3 tests/wheel/run_without_system_libs.py --wheel-dir build/wheel --plat manylinux_2_34_x86_64

Installs the repaired wheel into a fresh venv (wheel_venv.py), then runs
without_system_libs_check.py in it inside `unshare -m`: a mount namespace of that one process in
which /dev/null is bind-mounted over Debian's libtet, libhdf5_serial and libgomp, so the loader
cannot use them (the rest of the machine is unaffected). Exit status 77 (ctest: skipped) when
this machine allows no mount namespace, else the check's.
"""
import argparse
import os
import subprocess
import sys

import wheel_venv   # beside this file

# What the unrepaired module would take from Debian: TetGen, HDF5 (with its szip filter), OpenMP.
HIDDEN = ("libtet.so.1.5", "libhdf5_serial.so.103", "libsz.so.2", "libaec.so.0", "libgomp.so.1")
SYSTEM_LIBS = "/usr/lib/x86_64-linux-gnu"
SKIP = 77


def system_copies():
    """Real paths of the Debian copies of HIDDEN that exist on this machine."""
    paths = [os.path.realpath(os.path.join(SYSTEM_LIBS, name)) for name in HIDDEN]
    return [p for p in paths if os.path.isfile(p)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wheel-dir", required=True)
    parser.add_argument("--plat", required=True)
    args = parser.parse_args()
    probe = subprocess.run(["unshare", "-m", "--propagation", "private", "true"], capture_output=True, text=True)
    if probe.returncode != 0:
        print(f"skipped: no private mount namespace here (unshare -m: {probe.stderr.strip()}); run as root")
        return SKIP
    hidden = system_copies()
    mounts = " && ".join(f"mount --bind /dev/null '{p}'" for p in hidden) or "true"
    here = os.path.dirname(os.path.abspath(__file__))
    with wheel_venv.installed(args.wheel_dir, args.plat) as (venv, python, env, tmp):
        check = [python, "-I", os.path.join(here, "without_system_libs_check.py"), wheel_venv.SOURCE, tmp, *hidden]
        # sh runs the mounts inside the new namespace, then becomes the check ("$0" "$@").
        run = subprocess.run(["unshare", "-m", "--propagation", "private", "sh", "-c",
                              f'{mounts} && exec "$0" "$@"', *check], env=env, cwd=tmp)
        return run.returncode


if __name__ == "__main__":
    sys.exit(main())
