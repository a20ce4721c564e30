"""Runs the pytest suite inside Blender, either way Blender comes:

    blender -b --factory-startup --python-exit-code 1 -P run_tests.py -- [PYTEST ARGS]
    VENV/bin/python run_tests.py [PYTEST ARGS]        (the bpy module from the Python Package Index)

Blender's own interpreter executes pytest, so the tests see the real bpy. Exit status is non-zero on
any failure, error, or when no test ran.
"""
import os
import sys

import bpy  # noqa: F401  (first: a Python without bpy fails here, and says so)
import pytest

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
from blendgamer import compat  # noqa: E402

if compat.is_module():
    code = int(pytest.main(["-q", "-p", "no:cacheprovider", *sys.argv[1:]]))
    compat.end_module_process(code)
code = int(pytest.main(["-q", "-p", "no:cacheprovider", *sys.argv[sys.argv.index("--") + 1:]]))
# Blender ignores the script's return value; an exception is what --python-exit-code catches.
if code != 0:
    raise SystemExit(f"blender test suite failed (pytest exit code {code})")
