"""What the Blender tests share (not a test): generated meshes with known topology as objects,
snapshots of what an operator must not change, the checks of imported surfaces, a stand-in layout
that records a panel's draw(), and the comparison of an operator with its pygamer call."""
import os
import sys
import types

import bpy
import numpy as np

from blendgamer import _pygamer, background_job, compat, mesh_io

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python"))
import tet_meshes  # noqa: E402


# ---- generated meshes ------------------------------------------------------------------------
# Unit cube, triangles wound counter-clockwise seen from outside (checked in test_mesh_io by the
# signed volume, an independent argument: +1 for the unit cube).
CUBE_V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                   [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=np.float64)
CUBE_F = np.array([[0, 2, 1], [0, 3, 2],      # bottom z=0, normal -z
                   [4, 5, 6], [4, 6, 7],      # top z=1
                   [0, 1, 5], [0, 5, 4],      # front y=0
                   [2, 3, 7], [2, 7, 6],      # back y=1
                   [1, 2, 6], [1, 6, 5],      # right x=1
                   [3, 0, 4], [3, 4, 7]],     # left x=0
                  dtype=np.int32)


def signed_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def grid(n, quads=False):
    """An open n x n grid of unit squares in z=0: (n+1)^2 vertices, 4n boundary edges.
    Triangles (two per square) or quads."""
    xs, ys = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="xy")
    V = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)]).astype(np.float64)
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    if quads:
        return V, np.column_stack([a, b, c, d]).astype(np.int32)
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return V, F.astype(np.int32)


def two_cubes_sharing_a_vertex():
    """Cube [0,1]^3 and cube [1,2]^3 glued at (1,1,1): 15 vertices, one bow-tie vertex."""
    V2 = CUBE_V + 1.0
    V = np.concatenate([CUBE_V, V2])
    F2 = CUBE_F + 8
    F2[F2 == 8] = 6               # vertex 8 = (1,1,1) is the first cube's vertex 6
    F2[F2 > 8] -= 1
    V = np.delete(V, 8, axis=0)
    return V, np.concatenate([CUBE_F, F2]).astype(np.int32)


def add_object(name, V, F, location=(0, 0, 0)):
    """Makes a mesh object from vertex and face lists, links it and makes it active."""
    me = bpy.data.meshes.new(name)
    me.from_pydata([tuple(v) for v in np.asarray(V, dtype=float)], [],
                   [tuple(int(i) for i in f) for f in F])
    compat.repair_edge_selection(me)
    obj = bpy.data.objects.new(name, me)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def snapshot(obj):
    """Everything about a mesh that an operator must not change on failure."""
    me = obj.data
    co = np.empty(len(me.vertices) * 3, dtype=np.float32)
    me.vertices.foreach_get("co", co)
    loops = np.empty(len(me.loops), dtype=np.int32)
    me.loops.foreach_get("vertex_index", loops)
    edges = np.empty(len(me.edges) * 2, dtype=np.int32)
    me.edges.foreach_get("vertices", edges)
    sel = np.empty(len(me.vertices), dtype=bool)
    me.vertices.foreach_get("select", sel)
    attrs = sorted((a.name, a.domain, a.data_type) for a in me.attributes)
    return co.tobytes(), loops.tobytes(), edges.tobytes(), sel.tobytes(), attrs, me.name


# ---- imported surfaces -----------------------------------------------------------------------

def check_closed_oriented(obj):
    """The object's mesh is closed, manifold, consistently wound with positive volume (world
    coordinates); returns (arrays, volume)."""
    pygamer = _pygamer.load()
    arrays = mesh_io.read_mesh(obj, world=True)
    assert arrays.n_triangulated == 0
    mesh = pygamer.SurfaceMesh.from_arrays(arrays.vertices, arrays.faces)
    t = mesh.topology()
    assert t["closed"] and t["manifold"] and t["consistently_oriented"], \
        {k: t[k] for k in ("closed", "manifold", "consistently_oriented", "components")}
    assert len(t["isolated_vertices"]) == 0
    vol = signed_volume(arrays.vertices, arrays.faces)
    assert vol > 0
    return arrays, vol


def scene_snapshot():
    """What an import must not change when it fails."""
    return (sorted(o.name for o in bpy.data.objects), sorted(m.name for m in bpy.data.meshes))


def np_markers(obj):
    return mesh_io.read_markers(obj.data).astype(np.int64)


# ---- panels ------------------------------------------------------------------------------------

class LayoutRecorder:
    """Stands in for a UILayout: records every call of a draw() (sub-layouts record into the same
    list); prop(), template_list() and operator() check that what they name exists."""
    def __init__(self, log):
        self.__dict__["log"] = log

    def __getattr__(self, name):
        def call(*args, **kwargs):
            self.log.append((name, args, kwargs))
            if name == "prop":
                assert hasattr(args[0], args[1]), args[1]
            if name == "template_list":
                assert hasattr(args[2], args[3]) and hasattr(args[4], args[5])
            if name == "operator":
                assert hasattr(bpy.ops.gamer, args[0].split(".")[1]), args[0]
            return LayoutRecorder(self.log)
        return call

    def __setattr__(self, name, value):
        self.log.append(("set", name, value))


# ---- operators against pygamer ---------------------------------------------------------------

def rna(cls):
    return getattr(bpy.ops.gamer, cls.bl_idname.split(".")[1]).get_rna_type()


def default(cls, name):
    return rna(cls).properties[name].default


def drawn_redo_panel(cls, show_advanced):
    """The properties cls.draw lays out, in order, with every property at its default; and the
    layout log (rows' enabled flags among it)."""
    log = []
    values = {p.identifier: p.default for p in rna(cls).properties if p.identifier != "rna_type"}
    values.update(show_advanced=show_advanced)
    op = types.SimpleNamespace(layout=LayoutRecorder(log), main_options=cls.main_options,
                               advanced_options=cls.advanced_options, active_when=cls.active_when,
                               **values)
    cls.draw(op, bpy.context)
    return [c[1][1] for c in log if c[0] == "prop"], log


def icosphere(level):
    """The unit icosphere subdivided level times, (V, F) (tests/python/tet_meshes.py builds it)."""
    s = tet_meshes.icosphere((0.0, 0.0, 0.0), 1.0, level)
    return s["V"], s["F"]


def sphere_object(level=3, markers=True):
    V, F = icosphere(level)
    obj = add_object("sphere", V, F)
    if markers:
        z = V[F].mean(axis=1)[:, 2]
        mesh_io.write_mesh(obj, mesh_io.read_mesh(obj).vertices, F, np.where(z > 0.2, 7, 3))
    return obj


def set_selection(obj, sel):
    """Selects exactly these vertices (and the edges and faces between them)."""
    me = obj.data
    ev = mesh_io.edge_vertices(obj)
    loops = np.empty(len(me.loops), dtype=np.int32)
    me.loops.foreach_get("vertex_index", loops)
    bpy.context.tool_settings.mesh_select_mode = (True, False, False)
    mesh_io.write_selection(obj, sel, sel[ev].all(axis=1), sel[loops].reshape(-1, 3).all(axis=1))


def library_result(obj, call, use_selection=False, **kw):
    """What pygamer gives for the object's current arrays (the reference for the operator)."""
    a = mesh_io.read_mesh(obj)
    mesh = _pygamer.load().SurfaceMesh.from_arrays(a.vertices, a.faces, a.markers)
    mask = a.vertex_selection.copy() if use_selection else None
    if mask is not None:
        kw["mask"] = mask
    stats = call(mesh, **kw)
    return mesh.vertices, mesh.faces, mesh.markers, stats


def expect_same(obj, V, F, M):
    a = mesh_io.read_mesh(obj)
    assert np.array_equal(a.faces, F)
    assert np.array_equal(a.markers, M)
    assert np.allclose(a.vertices, V, atol=1e-6)  # Blender stores float32


def info_lines(capfd):
    """The INFO reports an operator call printed (Blender writes them to stdout as 'Info: ...')."""
    return [line[len("Info: "):] for line in capfd.readouterr().out.splitlines() if line.startswith("Info: ")]


def cancel_at_second_progress(monkeypatch):
    """Makes every background_job.Job cancel at its second progress report (as Esc would);
    returns the list of fractions reported."""
    calls = []
    progress = background_job.Job.progress

    def cancel(self, fraction, message):
        calls.append(fraction)
        self.cancel = len(calls) >= 2
        return progress(self, fraction, message)
    monkeypatch.setattr(background_job.Job, "progress", cancel)
    return calls


def expect_cancelled_at_second_progress(monkeypatch, capfd, obj, op, **kw):
    """Runs gamer.<op> on obj, cancelled at the second progress report: CANCELLED, a WARNING, and
    the mesh exactly as before."""
    before = snapshot(obj)
    calls = cancel_at_second_progress(monkeypatch)
    capfd.readouterr()
    assert getattr(bpy.ops.gamer, op)(**kw) == {'CANCELLED'}
    label = getattr(bpy.ops.gamer, op).get_rna_type().name
    assert f"Warning: {label}: cancelled, mesh unchanged" in capfd.readouterr().out.splitlines()
    assert len(calls) == 2
    assert snapshot(obj) == before
