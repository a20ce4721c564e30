"""docs/faq.md quotes error messages exactly; this test provokes each one and compares, so the FAQ
cannot drift from the code.

Each quoted message in the FAQ is a ```text block after a `<!-- faq-message: ID -->` comment.
pygamer messages are provoked for real (the last line of the traceback: `module.Class: message`);
the add-on's loader (blendgamer/_pygamer.py) is run in a subprocess (Debian's Blender for the
wrong-Python case, whose message names Blender's version); messages
that only Blender can show are matched against the string literals and f-strings of the add-on
source that produces them (see addon_patterns)."""
import ast
import importlib.util
import os
import pathlib
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

import pygamer
from pygamer import _core
from useless_inputs import IONS_PDB, flat_tetrahedron, one_labelled_voxel

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
FAQ = SOURCE / "docs" / "faq.md"
ADDON = SOURCE / "blendgamer"
INSTALLED_ADDON = "/root/.config/blender/3.4/scripts/addons/blendgamer"   # the path the FAQ shows


def faq_messages(text):
    blocks = re.findall(r"<!-- faq-message: (\S+) -->\n```text\n(.*?)\n```", text, re.S)
    ids = [i for i, _ in blocks]
    assert len(ids) == len(set(ids)), f"duplicate FAQ ids: {ids}"
    return dict(blocks)


def faq_blender_texts(text):
    """{ID: the text the add-on adds to message ID in Blender} (`<!-- faq-blender: ID -->` blocks)."""
    return dict(re.findall(r"<!-- faq-blender: (\S+) -->\n```text\n(.*?)\n```", text, re.S))


def printed(fn):
    """What Python prints as the last line of the traceback of fn()."""
    try:
        fn()
    except Exception as e:  # noqa: BLE001 - any error is what we want to see
        return f"{type(e).__module__}.{type(e).__qualname__}: {e}"
    pytest.fail(f"{fn} raised nothing")


# ---------------------------------------------------------------------------------- pygamer

V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])   # the outward unit tetrahedron


# An ATOM record whose z coordinate does not fit columns 47-54.
PDB_Z_OUT_OF_COLUMNS = "ATOM      1  N   ALA A   1      11.104   6.134  abc.def  1.00  0.00           N\n"


def tet():
    return pygamer.SurfaceMesh.from_arrays(V, F)


def flat_tet():
    return pygamer.SurfaceMesh.from_arrays(*flat_tetrahedron())


def off(path, coords, faces):
    lines = ["OFF", f"{len(coords)} {len(faces)} 0"] + [" ".join(map(str, c)) for c in coords]
    path.write_text("\n".join(lines + [f"3 {a} {b} {c}" for a, b, c in faces]) + "\n")
    return path.name


def with_child_fault(fault, fn):
    _core._set_tetgen_child_fault(fault)
    try:
        return printed(fn)
    finally:
        _core._set_tetgen_child_fault("none")


def two_tets_on_one_edge():
    """Second tetrahedron on the far side of edge (0, 1): that edge has 4 faces."""
    V2 = np.vstack([V, [[0, -1, 0], [0, 0, -1]]])
    return pygamer.SurfaceMesh.from_arrays(V2, np.vstack([F, [[0, 1, 4], [0, 5, 1], [0, 4, 5], [1, 5, 4]]]))


def one_face_flipped():
    G = F.copy()
    G[3] = G[3][::-1]
    return pygamer.SurfaceMesh.from_arrays(V, G)


def pierced_sphere():
    """A 1,280-face sphere around the tetrahedron whose top vertex is pushed through the bottom."""
    sphere = pygamer.enclosing_sphere([tet()], edge_length=0.2)
    W = sphere.vertices.copy()
    centre, top = W.mean(axis=0), np.argmax(W[:, 2])
    W[top] = centre + 1.3 * (centre - W[top])
    sphere.set_vertices(W)
    return sphere


def outside_region_point():
    m = tet()
    m.region_point = (5, 5, 5)
    return m


PYGAMER = {
    "read-not-a-number": lambda d: printed(lambda: pygamer.read(
        off(d / "broken.off", [(0, 0, 0), (1, 0, "x"), (0, 1, 0), (0, 0, 1)], F))),
    "read-index-out-of-range": lambda d: printed(lambda: pygamer.read(
        off(d / "badindex.off", V.astype(int), [F[0], F[1], (0, 3, 9), F[3]]))),
    "read-missing-file": lambda d: printed(lambda: pygamer.read("missing.off")),
    "read-unknown-format": lambda d: printed(lambda: pygamer.read(
        (d / "mesh.xyz").write_text("0 0 0\n") and "mesh.xyz")),
    "read-pdb-bad-column": lambda d: printed(lambda: pygamer.read_molecule(
        (d / "bad.pdb").write_text(PDB_Z_OUT_OF_COLUMNS) and "bad.pdb")),
    "read-pdb-hetatm-only": lambda d: printed(lambda: pygamer.molecular_surface(
        (d / "ions.pdb").write_text(IONS_PDB) and "ions.pdb")),
    "labels-none": lambda d: printed(lambda: pygamer.label_surfaces(np.zeros((2, 3, 4)))),
    "labels-one-voxel": lambda d: printed(lambda: pygamer.label_surfaces(one_labelled_voxel())),
    "tet-no-volume": lambda d: printed(lambda: pygamer.tetrahedralize(flat_tet())),
    "enclosing-no-size": lambda d: printed(lambda: pygamer.enclosing_box(
        [pygamer.SurfaceMesh.from_arrays(0 * V, F)])),
    "arrays-index-out-of-range": lambda d: printed(lambda: pygamer.SurfaceMesh.from_arrays(V, F + 1)),
    "unknown-option": lambda d: printed(lambda: pygamer.smooth_surface(tet(), iteration=3)),
    "tet-option-out-of-range": lambda d: printed(lambda: pygamer.tetrahedralize(tet(), min_dihedral_angle=80)),
    "tet-size-field-without-quality": lambda d: printed(lambda: pygamer.tetrahedralize(
        tet(), quality=False, size_field={"gradation": 1.3})),
    "tet-not-closed": lambda d: printed(lambda: pygamer.tetrahedralize(pygamer.SurfaceMesh.from_arrays(V, F[:3]))),
    "tet-not-manifold": lambda d: printed(lambda: pygamer.tetrahedralize(two_tets_on_one_edge())),
    "tet-not-oriented": lambda d: printed(lambda: pygamer.tetrahedralize(one_face_flipped())),
    "tet-self-intersecting": lambda d: printed(lambda: pygamer.tetrahedralize(
        pygamer.SurfaceMesh.from_arrays(np.vstack([V, V + 0.2]), np.vstack([F, F + 4])))),
    "tet-domains-cross": lambda d: printed(lambda: pygamer.tetrahedralize(
        [tet(), pygamer.SurfaceMesh.from_arrays(V + 0.2, F)])),
    "tet-region-point-outside": lambda d: printed(lambda: pygamer.tetrahedralize(outside_region_point())),
    "tetgen-crashed": lambda d: with_child_fault("segfault", lambda: pygamer.tetrahedralize(tet())),
    "tetgen-internal-error": lambda d: with_child_fault("throw", lambda: pygamer.tetrahedralize(tet())),
    "tetgen-out-of-memory": lambda d: with_child_fault("oom", lambda: pygamer.tetrahedralize(tet())),
    "tetgen-time-limit": lambda d: with_child_fault("hang", lambda: pygamer.tetrahedralize(tet(), time_limit=0.5)),
    "cancelled": lambda d: printed(lambda: pygamer.smooth_surface(tet(), progress=lambda f, m: False)),
    "repair-not-closed": lambda d: printed(lambda: pygamer.repair_self_intersections(
        pygamer.SurfaceMesh.from_arrays(np.vstack([V, V + 0.2]), np.vstack([F[1:], F + 4])))),
    "repair-hole-not-filled": lambda d: printed(lambda: pygamer.repair_self_intersections(
        pierced_sphere(), max_hole_edges=3)),
    "repair-tangled-throughout": lambda d: printed(lambda: pygamer.repair_self_intersections(
        pygamer.SurfaceMesh.from_arrays(np.vstack([V, V + 0.2]), np.vstack([F, F + 4])))),
}


# ------------------------------------------------------------ the add-on's module loader


def loader_error(tmp_path, bundle):
    """blendgamer/_pygamer.py's error() in a fresh process that cannot import pygamer from
    PYTHONPATH; with bundle, the add-on folder holds a pygamer whose _core was built for Python 3.10,
    and the process is Debian's Blender (the message names its version and Python)."""
    addon = tmp_path / "blendgamer"
    addon.mkdir()
    (addon / "__init__.py").write_text("")
    for name in ("_pygamer.py", "python_abi.py"):
        shutil.copy(ADDON / name, addon)
    code = "import blendgamer._pygamer as p; print('ERROR', p.error())"
    command = [sys.executable, "-c", code]
    if bundle:
        blender = shutil.which("blender")
        if blender is None:
            pytest.skip("blender is not installed")
        command = [blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python-expr",
                   f"import sys; sys.path.insert(0, {str(tmp_path)!r}); {code}"]
        built = pathlib.Path(pygamer.__file__).parent
        shutil.copytree(built, addon / "pygamer", ignore=shutil.ignore_patterns("__pycache__"))
        (core,) = (addon / "pygamer").glob("_core.cpython-*.so")
        core.rename(core.with_name(re.sub(r"cpython-3\d+", "cpython-310", core.name)))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(tmp_path)
    run = subprocess.run(command, env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    line = next(ln for ln in run.stdout.splitlines() if ln.startswith("ERROR "))
    return line[len("ERROR "):].replace(str(addon), INSTALLED_ADDON)


LOADER = {
    "addon-pygamer-missing": lambda d: loader_error(d, bundle=False),
    "addon-pygamer-wrong-python": lambda d: loader_error(d, bundle=True),
}


# ----------------------------------------------------- messages only Blender can show

# FAQ id -> the add-on file whose string literals / f-strings produce the message.
ADDON_ONLY = {
    "addon-cancelled-conditioning": "conditioning_base.py",
    "addon-cancelled-tetrahedralize": "tet_ops.py",
    "addon-coarsen-kept": "coarsen_ops.py",
    "addon-marker-taken": "boundary_ops.py",
    "addon-nothing-selected": "conditioning_base.py",
    "addon-no-faces-selected": "boundary_ops.py",
    "addon-repair-report": "repair_ops.py",
    "addon-newer-metadata": "metadata.py",
}


def _pattern(node):
    """A regex for a str constant or an f-string: literal parts exact, replacement fields any text."""
    if isinstance(node, ast.Constant):
        return re.escape(node.value)
    return "".join(re.escape(v.value) if isinstance(v, ast.Constant) else "(.+?)" for v in node.values)


def addon_patterns(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    pats = {_pattern(n) for n in ast.walk(tree)
            if (isinstance(n, ast.Constant) and isinstance(n.value, str)) or isinstance(n, ast.JoinedStr)}
    return [p for p in pats if len(re.sub(r"\(\.\+\?\)|\\", "", p)) >= 8]   # skip "", ", ", ...


def bl_labels():
    labels = set()
    for path in ADDON.glob("*.py"):
        labels |= set(re.findall(r'bl_label = "([^"]+)"', path.read_text(encoding="utf-8")))
    return labels


def explained_by_addon(message, path):
    """message is one literal/f-string of path, or two of them joined (a report built in two steps),
    after the prefixes the add-on puts in front: an operator's name, "GAMer: " and "WARNING: "."""
    prefix = "(?:(?:" + "|".join(map(re.escape, sorted(bl_labels()))) + "): |GAMer: (?:WARNING: )?)?"
    pats = addon_patterns(path)
    for a in pats:
        if re.fullmatch(prefix + a, message, re.S):
            return True
    return any(re.fullmatch(prefix + a + b, message, re.S) for a in pats for b in pats)


# -------------------------------------------------------------------------------- tests


def test_every_quoted_message_has_a_check_and_every_check_a_quote():
    quoted = set(faq_messages(FAQ.read_text(encoding="utf-8")))
    assert quoted == set(PYGAMER) | set(LOADER) | set(ADDON_ONLY)


@pytest.mark.parametrize("ident", sorted(PYGAMER) + sorted(LOADER))
def test_quoted_message_is_what_the_code_prints(ident, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)    # files are named relative to it, as the FAQ shows them
    expected = faq_messages(FAQ.read_text(encoding="utf-8"))[ident]
    provoke = PYGAMER.get(ident) or LOADER[ident]
    assert provoke(tmp_path) == expected


@pytest.mark.parametrize("ident", sorted(ADDON_ONLY))
def test_quoted_addon_message_is_in_the_addon_source(ident):
    message = faq_messages(FAQ.read_text(encoding="utf-8"))[ident]
    assert explained_by_addon(message, ADDON / ADDON_ONLY[ident]), \
        f"{ident}: {message!r} is not produced by blendgamer/{ADDON_ONLY[ident]}"


def test_the_addon_matcher_rejects_changed_text():
    ok = "Smooth: no vertex is selected (Edit Mode works on the selection)"
    assert explained_by_addon(ok, ADDON / "conditioning_base.py")
    assert not explained_by_addon(ok.replace("no vertex", "no vertices"), ADDON / "conditioning_base.py")
    assert not explained_by_addon("Nonsense: " + ok.split(": ", 1)[1], ADDON / "conditioning_base.py")


def fix_hints():
    """blendgamer/fix_hints.py, which needs no bpy, loaded without the add-on's package."""
    spec = importlib.util.spec_from_file_location("fix_hints", ADDON / "fix_hints.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_blender_text_follows_a_quoted_message():
    text = FAQ.read_text(encoding="utf-8")
    blender = faq_blender_texts(text)
    assert blender and set(blender) <= set(PYGAMER)
    for ident in blender:      # right after its message, where a reader looks for it
        assert re.search(rf"<!-- faq-message: {ident} -->\n```text\n[^`]*```\n\n[^`<]*<!-- faq-blender: {ident} -->",
                         text), ident


@pytest.mark.parametrize("ident", sorted(PYGAMER))
def test_blender_text_is_what_the_add_on_makes_of_the_message(ident):
    """The FAQ quotes what the add-on adds in Blender exactly where it adds something; the Blender tests
    (tests/blender/test_fix_hints.py) show that the operators report it."""
    text = FAQ.read_text(encoding="utf-8")
    message = faq_messages(text)[ident].split(": ", 1)[1]     # without "pygamer._core.MeshError"
    in_blender = fix_hints().in_blender(message)
    quoted = faq_blender_texts(text).get(ident)
    if quoted is None:
        assert in_blender == message, f"{ident}: the add-on changes the message but the FAQ does not say how"
    else:
        assert quoted not in message and quoted in in_blender


def test_the_keep_reasons_table_lists_exactly_keep_reasons():
    table = FAQ.read_text(encoding="utf-8").split("<!-- faq-keep-reasons -->", 1)[1].split("\n\n", 1)[0]
    assert tuple(re.findall(r"^\| `(\w+)` \|", table, re.M)) == pygamer.KEEP_REASONS
