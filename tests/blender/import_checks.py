"""Shared checks for the import and enclosing-domain tests (inside Blender)."""
import bpy
import numpy as np

from blendgamer import _pygamer, mesh_io
from meshes import signed_volume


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
