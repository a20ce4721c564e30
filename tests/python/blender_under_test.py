"""The Blender that the tests drive as a user's shell would: GAMER_BLENDER, when set, else
Debian's `blender` on PATH.

GAMER_BLENDER is either a Blender executable or the Python of a virtual environment holding the
bpy module from the Python Package Index (build/venv/bpy-X.Y/bin/python). Both run the same
scripts the same way: `command(script, *args)` gives the command line that runs Blender's
factory startup, then each script as `blender -b --factory-startup -P SCRIPT -- ARGS` would,
with ARGS after "--" in sys.argv, and exits non-zero when a script raises.
"""
import os
import pathlib
import shutil
import subprocess

import pytest


def is_module(blender):
    """True when `blender` is a Python with the bpy module rather than a Blender executable."""
    return os.path.basename(blender).startswith("python")


BLENDER = os.environ.get("GAMER_BLENDER") or shutil.which("blender")
SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BATCH = SOURCE / "blendgamer" / "batch.py"
IS_MODULE = BLENDER is not None and is_module(BLENDER)
NO_WINDOW = "the bpy module has no window: live-window tests run in a Blender executable only"

# The bpy module starts without running any script: give it what `blender -b --factory-startup
# -P A -P B -- ARGS` gives scripts A and B (factory settings, "--" and ARGS in sys.argv, exit
# status 1 when one raises), and end the process as blendgamer.compat says bpy needs.
_MODULE_RUNNER = """
import runpy, sys, traceback
import bpy
sys.path.insert(0, {source!r})
from blendgamer import compat
split = sys.argv.index("--")
scripts, sys.argv = sys.argv[1:split], [sys.argv[0], *sys.argv[split:]]
bpy.ops.wm.read_factory_settings()
code = 0
try:
    for script in scripts:
        runpy.run_path(script, run_name="__main__")
except SystemExit as exc:
    if isinstance(exc.code, str):
        print(exc.code, file=sys.stderr)
    code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
except BaseException:
    traceback.print_exc()
    code = 1
compat.end_module_process(code)
"""


def require():
    """Skips the calling test when no Blender is available."""
    if BLENDER is None:
        pytest.skip("no Blender: blender is not installed and GAMER_BLENDER is not set")


def command(*scripts, args=(), blender=None):
    """The command line that runs the scripts, in order, in `blender` (default: the Blender
    under test)."""
    if blender is None:
        require()
        blender = BLENDER
    scripts = [str(s) for s in scripts]
    if is_module(blender):
        return [blender, "-c", _MODULE_RUNNER.format(source=str(SOURCE)), *scripts, "--",
                *map(str, args)]
    options = [a for s in scripts for a in ("-P", s)]
    return [blender, "-b", "--factory-startup", "--python-exit-code", "1", *options, "--",
            *map(str, args)]


def run_batch(*args, before=(), timeout=600, env=None, blender=None):
    """Runs blendgamer/batch.py with args (the job and its options) in `blender` (default: the
    Blender under test); `before`: scripts to run first (e.g. to inject a failure). Returns the
    CompletedProcess."""
    return subprocess.run(command(*before, BATCH, args=args, blender=blender),
                          capture_output=True, text=True,
                          timeout=timeout, env=env if env is not None else os.environ.copy())
