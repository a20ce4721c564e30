"""Blender's own importers read the PLY, OBJ and STL files pygamer writes (issue 20, section 4).

The importers differ between releases: Blender 3.4 has the Python add-ons import_mesh.ply and
import_mesh.stl and the C++ wm.obj_import and wm.stl_import; 4.x and 5.0 have only wm.ply_import,
wm.obj_import and wm.stl_import. Each test runs every importer of its format that this Blender
has (and fails when it has none). Compared with the mesh written: counts, and the corners of every
face in order (so coordinates, face order and winding; Blender stores float32). Blender's PLY
importers drop face properties, so PLY markers cannot be checked here (meshio reads them:
tests/python/test_foreign_readers.py); OBJ groups are checked where the importer can split by
them."""
import os

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer

# (module of bpy.ops, operator, keyword arguments that keep the file's axes). OBJ importers turn
# -Z forward / Y up into Blender's axes by default; STL and PLY importers keep them.
IMPORTERS = {
    ".ply": [("wm", "ply_import", {}), ("import_mesh", "ply", {})],
    ".obj": [("wm", "obj_import", {"forward_axis": 'Y', "up_axis": 'Z'})],
    ".stl": [("wm", "stl_import", {}), ("import_mesh", "stl", {})],
}


def _available(ext):
    # `in dir(...)`, not hasattr: bpy.ops.<module> answers any attribute name with an operator
    # proxy, so hasattr is True for operators this Blender does not have.
    found = [(m, op, kw) for m, op, kw in IMPORTERS[ext] if op in dir(getattr(bpy.ops, m))]
    assert found, f"this Blender {bpy.app.version_string} has no importer for {ext}"
    return found


@pytest.fixture
def marked_icosahedron(data_dir):
    """The test data's icosahedron moved off the axes, faces 0-4 marker 7, 5-9 marker -3."""
    pygamer = _pygamer.load()
    src = pygamer.read(os.path.join(data_dir, "test_meshes", "gamer_small", "icosa.off"))
    markers = np.zeros(src.n_faces, dtype=np.int32)
    markers[0:5], markers[5:10] = 7, -3
    return pygamer.SurfaceMesh.from_arrays(src.vertices * 1.3 + [0.1, -2.5, 3.7], src.faces,
                                           markers)


def _import(module, op, path, **options):
    before = set(bpy.data.objects)
    assert getattr(getattr(bpy.ops, module), op)(filepath=str(path), **options) == {'FINISHED'}
    return [o for o in bpy.data.objects if o not in before]


def _corners(obj):
    """(faces, 3, 3) float32 world coordinates of each triangle's corners, in loop order."""
    me = obj.data
    assert all(len(p.vertices) == 3 for p in me.polygons)
    co = np.empty(len(me.vertices) * 3, dtype=np.float32)
    me.vertices.foreach_get("co", co)
    loops = np.empty(len(me.loops), dtype=np.int32)
    me.loops.foreach_get("vertex_index", loops)
    assert obj.matrix_world == obj.matrix_world.Identity(4)
    return co.reshape(-1, 3)[loops.reshape(-1, 3)]


def _check_same(obj, mesh):
    assert (len(obj.data.vertices), len(obj.data.polygons)) == (mesh.n_vertices, mesh.n_faces)
    expected = mesh.vertices[mesh.faces].astype(np.float32)
    assert (_corners(obj) == expected).all()


@pytest.mark.parametrize("ext,binary", [(".ply", True), (".ply", False), (".obj", False),
                                        (".stl", True), (".stl", False)])
def test_blender_importers_read_what_we_write(marked_icosahedron, tmp_path, ext, binary):
    path = tmp_path / f"ico{ext}"
    marked_icosahedron.write(str(path), binary=binary)
    for module, op, options in _available(ext):
        new = _import(module, op, path, **options)
        assert len(new) == 1, (module, op, [o.name for o in new])
        _check_same(new[0], marked_icosahedron)


def test_blender_obj_importer_splits_our_marker_groups(marked_icosahedron, tmp_path):
    path = tmp_path / "ico.obj"
    marked_icosahedron.write(str(path))
    if "use_split_groups" not in bpy.ops.wm.obj_import.get_rna_type().properties:
        pytest.skip(f"Blender {bpy.app.version_string}'s OBJ importer cannot split by group")
    new = _import("wm", "obj_import", path, forward_axis='Y', up_axis='Z', use_split_groups=True)
    faces = {o.name: len(o.data.polygons) for o in new}
    assert faces == {"marker_7": 5, "marker_-3": 5, "marker_0": 10}
