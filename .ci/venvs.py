#!/usr/bin/env python3
"""Makes the virtual environments listed in a requirements file: venvs.py REQUIREMENTS DIR

REQUIREMENTS is split at lines "# venv: NAME"; each section's pinned lines are installed, with
--no-deps, into DIR/NAME (made with this interpreter and --system-site-packages). A venv whose
installed pins already equal its section is left alone, so a second run costs nothing.
"""
import os
import re
import subprocess
import sys
import venv

SECTION = re.compile(r"#\s*venv:\s*(\S+)")
PIN = re.compile(r"^[A-Za-z0-9_.\-]+==[A-Za-z0-9_.+\-]+$")


def sections(path):
    """{venv name: [pinned requirement]} in file order; every requirement must be pinned."""
    found, name = {}, None
    with open(path) as f:
        for number, raw in enumerate(f, 1):
            line = raw.strip()
            match = SECTION.match(line)
            if match:
                name = match.group(1)
                found.setdefault(name, [])
            elif line and not line.startswith("#"):
                if name is None:
                    sys.exit(f"{path}:{number}: '{line}' comes before any '# venv: NAME' line")
                if not PIN.match(line):
                    sys.exit(f"{path}:{number}: '{line}' is not pinned as NAME==VERSION")
                found[name].append(line)
    return found


def make(directory, pins):
    stamp = os.path.join(directory, "gamer-requirements.txt")
    wanted = "\n".join(pins) + "\n"
    if os.path.exists(stamp) and open(stamp).read() == wanted:
        return
    print(f"virtual environment {directory}: {' '.join(pins)}", flush=True)
    venv.EnvBuilder(system_site_packages=True, clear=True, with_pip=True).create(directory)
    python = os.path.join(directory, "bin", "python")
    subprocess.run([python, "-m", "pip", "install", "-q", "--no-deps", "--disable-pip-version-check",
                    *pins], check=True)
    with open(stamp, "w") as f:
        f.write(wanted)


def main():
    requirements, root = sys.argv[1:3]
    for name, pins in sections(requirements).items():
        make(os.path.join(root, name), pins)


if __name__ == "__main__":
    main()
