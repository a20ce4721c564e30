"""Sphinx configuration of the pygamer API reference (docs/api; built by the CMake target `docs`).

The reference is generated from the docstrings of the installed or built pygamer, so the module
must be importable: the `docs` target sets PYTHONPATH to the build's python/ folder, and
GAMER_PYTHON_DIR does the same when sphinx-build is run by hand.
"""
import os
import re
import sys

if os.environ.get("GAMER_PYTHON_DIR"):
    sys.path.insert(0, os.environ["GAMER_PYTHON_DIR"])

import pygamer  # noqa: E402  (after the path is set)
from sphinx.pycode import ModuleAnalyzer  # noqa: E402

project = "pygamer"
author = "GAMer developers"
release = str(pygamer.__version__)  # a str subclass (callable, as GAMer 2's was); Sphinx wants str
version = ".".join(release.split("+")[0].split(".")[:2])

extensions = ["sphinx.ext.autodoc"]
exclude_patterns = ["_build"]
html_theme = "alabaster"          # Sphinx's built-in theme: nothing beyond python3-sphinx needed
html_static_path = []
html_show_sourcelink = False

autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": True}
# The options structs and meshes are pybind11 classes; their __init__ only says "Initialize self".
autoclass_content = "class"

# Types named in pybind11 signatures that have no page here (no intersphinx: the build is offline).
nitpick_ignore_regex = [
    ("py:class", r"numpy\..*"),
    ("py:class", r"handle"),        # pybind11's name for "any Python object"
    ("py:class", r"os\.PathLike"),
]

# The compiled classes live in pygamer._core but are documented under the names users type
# (pygamer.SurfaceMesh); signatures are rewritten to match so that their links resolve.
_CORE_REEXPORTED = sorted((n for n in dir(pygamer) if not n.startswith("_")
                           and getattr(getattr(pygamer, n), "__module__", "") == "pygamer._core"),
                          key=len, reverse=True)


def _public_name(match):
    name = match.group(1)
    return "pygamer." + name if name in _CORE_REEXPORTED else match.group(0)


def _rewrite_signature(app, what, name, obj, options, signature, return_annotation):
    fix = lambda s: s and re.sub(r"pygamer\._core\.(\w+)", _public_name, s)  # noqa: E731
    return fix(signature), fix(return_annotation)


def _skip_reexported(app, what, name, obj, skip, options):
    """On the pygamer._core page, leave out what the other pages document under pygamer."""
    if what == "module" and name in _CORE_REEXPORTED and getattr(pygamer, name) is obj:
        return True
    return None


def _data_doc(app, what, name, obj, options, lines):
    """Constants re-exported by pygamer (KEEP_REASONS, TET_FORMATS) keep the `#:` comment of the
    submodule that defines them; without this autodoc would show the docstring of tuple."""
    if what != "data" or not name.startswith("pygamer."):
        return
    for modname, module in sorted(sys.modules.items()):
        if not modname.startswith("pygamer.") or not getattr(module, "__file__", "").endswith(".py"):
            continue
        for attr, value in vars(module).items():
            comment = ModuleAnalyzer.for_module(modname).find_attr_docs().get(("", attr))
            if value is obj and comment:
                lines[:] = list(comment)
                return


def setup(app):
    app.connect("autodoc-process-docstring", _data_doc)
    app.connect("autodoc-process-signature", _rewrite_signature)
    app.connect("autodoc-skip-member", _skip_reexported)
