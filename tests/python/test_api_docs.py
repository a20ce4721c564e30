"""The pygamer API reference (docs/api) builds without a single Sphinx warning and documents every
public name, so a new function without a docstring, or one left out of the pages, fails CI."""
import html.parser
import os
import pathlib
import subprocess
import sys
import types

import pytest

import pygamer
from pygamer import _core, tet_report

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
API = SOURCE / "docs" / "api"


class _Entries(html.parser.HTMLParser):
    """id of every documented object (<dt id=...>) -> the text of its <dd>, without the text of
    nested descriptions (a class's members are entries of their own)."""

    def __init__(self):
        super().__init__()
        self.entries = {}
        self._stack = []          # open dt/dd/dl elements: [tag, id or None, collected text]
        self._pending = None      # id of the dt whose dd comes next

    def handle_starttag(self, tag, attrs):
        if tag in ("dl", "dt", "dd"):
            ident = dict(attrs).get("id") if tag == "dt" else (self._pending if tag == "dd" else None)
            if tag == "dd":
                self._pending = None
            self._stack.append([tag, ident, []])

    def handle_endtag(self, tag):
        if tag not in ("dl", "dt", "dd") or not self._stack:
            return
        name, ident, text = self._stack.pop()
        if name == "dt" and ident:
            self._pending = ident
        elif name == "dd" and ident:
            self.entries[ident] = " ".join("".join(text).split())

    def handle_data(self, data):
        if self._stack and self._stack[-1][0] == "dd":
            self._stack[-1][2].append(data)


def entries(html_text):
    parser = _Entries()
    parser.feed(html_text)
    return parser.entries


def _members(prefix, cls):
    """Public attributes a class defines itself (methods, properties), as documented ids."""
    return [f"{prefix}.{name}" for name in vars(cls) if not name.startswith("_")]


def expected_ids():
    """Every public name users can reach: pygamer's namespace (modules aside), the members of its
    classes, pygamer.tet_report, and what pygamer._core has beyond what pygamer re-exports."""
    ids = []
    for name in dir(pygamer):
        obj = getattr(pygamer, name)
        if name.startswith("_") or isinstance(obj, types.ModuleType):
            continue
        ids.append(f"pygamer.{name}")
        if isinstance(obj, type) and not issubclass(obj, BaseException):
            ids += _members(f"pygamer.{name}", obj)
    ids += [f"pygamer.tet_report.{n}" for n, f in vars(tet_report).items()
            if not n.startswith("_") and isinstance(f, types.FunctionType) and f.__module__ == tet_report.__name__]
    for name in dir(_core):
        obj = getattr(_core, name)
        if name.startswith("_") or getattr(pygamer, name, None) is obj:
            continue
        ids.append(f"pygamer._core.{name}")
        if isinstance(obj, type) and not issubclass(obj, BaseException):
            ids += _members(f"pygamer._core.{name}", obj)
    return ids


# What autodoc shows when an object has no docstring of its own but its type has one.
_INHERITED = tuple((t.__doc__ or "").strip().splitlines()[0] for t in (tuple, dict, list, str, int, object))


def undocumented(ids, documented):
    """The ids missing from the pages or described by nothing but a signature / their type's doc."""
    bad = []
    for ident in ids:
        text = documented.get(ident)
        if text is None:
            bad.append(f"{ident}: not in the reference (add it to a page in docs/api)")
        elif not text or text.startswith(_INHERITED):
            bad.append(f"{ident}: no docstring")
    return bad


def test_the_checker_reports_missing_and_empty_entries():
    page = """<dl class="py function"><dt class="sig" id="pygamer.f">f()</dt><dd><p>Does f.</p></dd></dl>
    <dl class="py class"><dt id="pygamer.C">C</dt><dd><p></p>
      <dl><dt id="pygamer.C.n">n</dt><dd></dd></dl>
      <dl><dt id="pygamer.C.m">m</dt><dd><p>Built-in immutable sequence.</p></dd></dl></dd></dl>"""
    documented = entries(page)
    assert documented["pygamer.f"] == "Does f."
    assert documented["pygamer.C"] == ""          # the members' text is not the class's
    assert undocumented(["pygamer.f", "pygamer.C.n", "pygamer.C.m", "pygamer.g"], documented) == [
        "pygamer.C.n: no docstring", "pygamer.C.m: no docstring",
        "pygamer.g: not in the reference (add it to a page in docs/api)"]


def test_api_reference_builds_without_warnings_and_documents_every_public_name(tmp_path):
    try:
        import sphinx  # noqa: F401
    except ImportError:
        pytest.fail("Sphinx is missing: apt-get install python3-sphinx (listed in .ci/packages.txt)")
    out = tmp_path / "html"
    env = dict(os.environ, GAMER_PYTHON_DIR=str(pathlib.Path(pygamer.__file__).parents[1]))
    run = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-n", "-q", "-b", "html",
                          str(API), str(out)], env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, f"sphinx-build failed:\n{run.stderr}"
    assert run.stderr.strip() == "", run.stderr
    documented = {}
    for page in out.glob("*.html"):
        documented.update(entries(page.read_text(encoding="utf-8")))
    ids = expected_ids()
    assert "pygamer.smooth_surface" in ids and "pygamer.SurfaceMesh.n_faces" in ids
    assert "pygamer.TetOptions.max_volume" in ids and "pygamer._core.TetOptions" not in ids
    assert undocumented(ids, documented) == []
