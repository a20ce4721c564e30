"""Generated meshes with known topology, as Blender objects (helpers for the Blender tests)."""
import bpy
import numpy as np

from blendgamer import compat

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
