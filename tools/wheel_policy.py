#!/usr/bin/env python3
"""Checks that a wheel, or a compiled module with its bundled libraries, meets a manylinux policy.

    build/venv/tools/bin/python tools/wheel_policy.py --plat manylinux_2_34_x86_64 FILE...

FILE is a wheel, or a shared object (e.g. an add-on's pygamer/_core*.so): then the folder that
holds it, with everything below it, is what travels, so it is packed into a temporary wheel.
Either way the verdict is auditwheel's own (`auditwheel show --json`, run by this interpreter,
which must have auditwheel: the tools venv of .ci/setup). A FILE passes when
  * no library outside the policy is needed (auditwheel's external_libs is empty): everything
    that is not part of the base system travels inside and is found there (RUNPATH $ORIGIN...);
  * its symbol versions (glibc, libstdc++, ...) are no newer than PLAT allows: auditwheel's tag
    for it is PLAT or an older, more compatible one.
Prints one line per FILE and exits 1 when any fails. As a module: check(path, plat) returns the
list of problems (empty when the file passes).
"""
import argparse
import base64
import hashlib
import json
import os
import re
import subprocess
import sys
import tempfile
import zipfile

TAG = re.compile(r"^manylinux_(\d+)_(\d+)_(\w+)$")


def glibc_of(tag):
    """(major, minor) of a manylinux_X_Y_arch tag; None for linux_* (no manylinux compliance)."""
    match = TAG.match(tag)
    return (int(match.group(1)), int(match.group(2))) if match else None


def show(wheel):
    """auditwheel's report on a wheel as a dict (schema: auditwheel/show-schema.json)."""
    result = subprocess.run([sys.executable, "-m", "auditwheel", "show", "--json", wheel],
                            capture_output=True, text=True)
    try:
        report = json.loads(result.stdout)
    except json.JSONDecodeError:
        raise RuntimeError(f"auditwheel show --json {wheel} printed no JSON (exit {result.returncode}): "
                           f"{result.stderr.strip() or result.stdout.strip()}") from None
    if "error" in report:
        raise RuntimeError(f"auditwheel cannot analyse {wheel}: {report['error']}")
    return report


def problems(report, plat):
    """What keeps an `auditwheel show --json` report from meeting plat (empty list: it meets it)."""
    wanted = glibc_of(plat)
    if wanted is None:
        raise ValueError(f"{plat!r} is not a manylinux_X_Y_arch platform")
    if report.get("pure"):
        return ["it holds no compiled code: there is nothing to check"]
    found = []
    external = report["external_libs"]
    if external:
        found.append("needs libraries from outside the policy (they must travel inside): " +
                     ", ".join(f"{name} ({path or 'not found'})" for name, path in external.items()))
    symbols = glibc_of(report["sym_tag"])
    if symbols is None or symbols > wanted:
        found.append(f"its symbol versions need {report['sym_tag']}, newer than {plat}: "
                     f"{json.dumps(report['versioned_symbols'])}")
    overall = glibc_of(report["overall_tag"])
    if not found and (overall is None or overall > wanted):   # ISA extensions, UCS-2, PyFPE
        found.append(f"auditwheel rates it {report['overall_tag']}, not {plat}: "
                     f"unsupported ISA {report['unsupported_isa']}, UCS-2 {report['ucs2']}, PyFPE {report['pyfpe']}")
    arch = TAG.match(plat).group(3)
    if not report["overall_tag"].endswith(arch):
        found.append(f"is for {report['overall_tag']}, not {arch}")
    return found


def as_wheel(shared_object, folder):
    """A throwaway wheel holding the folder of shared_object (what an add-on ships), for auditwheel.

    auditwheel reads the wheel's files from its RECORD, so that lists every file with its hash."""
    root = os.path.dirname(os.path.abspath(shared_object))
    wheel = os.path.join(folder, "bundle-0-py3-none-linux_x86_64.whl")
    record = []
    with zipfile.ZipFile(wheel, "w") as zf:
        def add(name, data):
            zf.writestr(name, data)
            digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
            record.append(f"{name},sha256={digest},{len(data)}")
        for here, _, files in os.walk(root):
            for name in files:
                path = os.path.join(here, name)
                with open(path, "rb") as f:
                    add(os.path.join("bundle", os.path.relpath(path, root)), f.read())
        add("bundle-0.dist-info/WHEEL", b"Wheel-Version: 1.0\nRoot-Is-Purelib: false\nTag: py3-none-linux_x86_64\n")
        add("bundle-0.dist-info/METADATA", b"Metadata-Version: 2.1\nName: bundle\nVersion: 0\n")
        record.append("bundle-0.dist-info/RECORD,,")
        zf.writestr("bundle-0.dist-info/RECORD", "\n".join(record) + "\n")
    return wheel


def check(path, plat):
    """Problems of a wheel or of a shared object with its folder against plat ([] when it passes)."""
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path} does not exist")
    if path.endswith(".whl"):
        return problems(show(path), plat)
    with tempfile.TemporaryDirectory() as tmp:
        return problems(show(as_wheel(path, tmp)), plat)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plat", required=True, help="e.g. manylinux_2_34_x86_64")
    parser.add_argument("files", nargs="+", metavar="FILE", help="a .whl, or a .so with its bundled libraries")
    args = parser.parse_args(argv)
    failed = False
    for path in args.files:
        try:
            found = check(path, args.plat)
        except (OSError, RuntimeError, ValueError) as e:
            found = [str(e)]
        failed |= bool(found)
        print(f"{path}: " + ("; ".join(found) if found else f"meets {args.plat}, no external library"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
