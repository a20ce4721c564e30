"""Runs the pytest suite inside Blender: blender -b --factory-startup --python-exit-code 1 -P run_tests.py -- DIR

Blender's own interpreter executes pytest, so the tests see the real bpy. Exit status is non-zero on
any failure, error, or when no test ran.
"""
import sys

import pytest

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
code = pytest.main(["-q", "-p", "no:cacheprovider", *args])
# Blender ignores the script's return value; an exception is what --python-exit-code catches.
if code != 0:
    raise SystemExit(f"blender test suite failed (pytest exit code {int(code)})")
