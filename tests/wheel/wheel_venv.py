"""A fresh virtual environment with the repaired pygamer wheel installed (for the wheel tests).

installed(wheel_dir, plat) is a context manager: it makes a venv with this interpreter and
--system-site-packages in a temporary folder (Debian's runtime Python packages visible, the build
tree not), pip-installs the one pygamer-*-PLAT.whl of wheel_dir offline (numpy, its dependency,
comes from Debian) and yields (venv folder, its python, an environment without PYTHONPATH,
PYTHONHOME and GAMER_BUILD_DIR, the temporary folder to work in).
"""
import contextlib
import glob
import os
import subprocess
import sys
import tempfile

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def the_wheel(folder, plat):
    found = glob.glob(os.path.join(os.path.abspath(folder), f"pygamer-*-{plat}.whl"))
    if len(found) != 1:
        sys.exit(f"expected exactly one pygamer-*-{plat}.whl in {folder}, found {found}: "
                 "cmake --build build --target wheel")
    return found[0]


@contextlib.contextmanager
def installed(wheel_dir, plat):
    wheel = the_wheel(wheel_dir, plat)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "GAMER_BUILD_DIR", "PYTHONHOME")}
    env.setdefault("GAMER_SOURCE_DIR", SOURCE)
    with tempfile.TemporaryDirectory(prefix="pygamer-wheel-") as tmp:
        venv = os.path.join(tmp, "venv")
        subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv], check=True)
        python = os.path.join(venv, "bin", "python")
        subprocess.run([python, "-m", "pip", "install", "--no-index", "--disable-pip-version-check", "-q", wheel],
                       check=True, env=env, cwd=tmp)
        yield venv, python, env, tmp
