"""Finds the pygamer module for the add-on.

The release zip (package_addon.py) bundles the compiled module as blendgamer/pygamer/; a
development checkout has no bundled copy and uses a `pygamer` found on sys.path instead
(for example PYTHONPATH=build/python, as ctest sets it). The import is lazy, so the add-on
still registers (and the Info panel can say what is wrong) when the module is missing.

A bundled module built for another Python minor version is not imported at all: the error then
names both Pythons and the download that fits (python_abi.mismatch_message), instead of the
ImportError a foreign extension module gives (or worse, a crash of a mismatched ABI).
"""
import importlib
import os
import sys

from . import python_abi


class PygamerUnavailable(ImportError):
    """pygamer could not be imported; the message says why and what to do."""


_BUNDLED_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "pygamer")
_module = None
_error = None


def bundled_dir():
    """The folder a release zip puts the compiled module in (it may not exist)."""
    return _BUNDLED_DIR


def load():
    """Returns the pygamer module, importing it on first use; raises PygamerUnavailable."""
    global _module, _error
    if _module is not None:
        return _module
    if _error is not None:
        raise PygamerUnavailable(_error)
    if os.path.isdir(_BUNDLED_DIR):
        _error = _bundled_mismatch()
        if _error is not None:
            raise PygamerUnavailable(_error)
        try:
            _module = importlib.import_module(".pygamer", __package__)
            return _module
        except ImportError as exc:
            _error = (f"the pygamer module bundled in {_BUNDLED_DIR} failed to load ({exc}); "
                      "install the blendgamer zip built for this platform and this Blender's "
                      "Python version")
            raise PygamerUnavailable(_error) from exc
    try:
        _module = importlib.import_module("pygamer")
        return _module
    except ImportError as exc:
        _error = (f"pygamer is not available ({exc}): this copy of the add-on has no bundled "
                  "module; install a release zip made by package_addon.py, or put a pygamer "
                  "build on PYTHONPATH before starting Blender")
        raise PygamerUnavailable(_error) from exc


def _bundled_mismatch():
    """The mismatch message when the bundled _core*.so is built for another Python, else None."""
    tags = {python_abi.module_python(name) for name in os.listdir(_BUNDLED_DIR)
            if name.startswith("_core.")} - {None}
    if len(tags) != 1:
        return None     # no tagged module: the import below reports what is missing
    import bpy
    return python_abi.mismatch_message(bpy.app.version, sys.version_info, tags.pop())


def version():
    """pygamer.__version__, or None when the module cannot be imported."""
    try:
        return load().__version__
    except PygamerUnavailable:
        return None


def error():
    """Why pygamer is unavailable (a message), or None when it imports."""
    try:
        load()
        return None
    except PygamerUnavailable as exc:
        return str(exc)
