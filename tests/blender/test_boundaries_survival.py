"""Markers survive: Check Topology, the pygamer round trip (mesh_io -> SurfaceMesh -> mesh_io), and
the Blender Edit-Mode edits that keep face attributes. Edits that do not keep them are pinned down
too (docs/markers.md lists both)."""
import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, markers, mesh_io
from helpers import CUBE_F, CUBE_V, add_object

pygamer = _pygamer.load()
CUBE_MARKERS = np.array([5, 5, 7, 7, 0, 0, 9, 9, 0, 0, 0, 0], dtype=np.int32)


def hist(obj):
    v, c = np.unique(mesh_io.read_markers(obj.data), return_counts=True)
    return dict(zip(v.tolist(), c.tolist()))


@pytest.fixture
def cube():
    obj = add_object("cube", CUBE_V, CUBE_F)
    markers.write_face_markers(obj, CUBE_MARKERS)
    return obj


def edit(obj, selected_faces, action):
    bpy.context.tool_settings.mesh_select_mode = (False, False, True)
    mask = np.zeros(len(obj.data.polygons), dtype=bool)
    mask[list(selected_faces)] = True
    markers.apply_face_selection(obj, mask, 'SET')
    bpy.ops.object.mode_set(mode='EDIT')
    action()
    bpy.ops.object.mode_set(mode='OBJECT')


def test_check_topology_keeps_markers_in_object_and_edit_mode(cube):
    assert bpy.ops.gamer.check_topology() == {'FINISHED'}
    assert np.array_equal(mesh_io.read_markers(cube.data), CUBE_MARKERS)
    bpy.ops.object.mode_set(mode='EDIT')
    assert bpy.ops.gamer.check_topology() == {'FINISHED'}     # toggles modes to select
    bpy.ops.object.mode_set(mode='OBJECT')
    assert np.array_equal(mesh_io.read_markers(cube.data), CUBE_MARKERS)


def _by_triangle(V, F, markers):
    """{sorted vertex coordinates of a face: marker}, independent of face order and winding."""
    return {tuple(sorted(map(tuple, np.round(V[f], 9)))): int(m) for f, m in zip(F, markers)}


def test_pygamer_round_trip_keeps_markers_per_face(cube):
    a = mesh_io.read_mesh(cube)
    F = a.faces.copy()
    F[[2, 7]] = F[[2, 7]][:, ::-1]              # two faces wound the wrong way: orient() flips
    mesh = pygamer.SurfaceMesh.from_arrays(a.vertices, F, a.markers)
    assert np.array_equal(np.asarray(mesh.markers), CUBE_MARKERS)
    mesh.orient()
    copy = mesh.copy()
    V2, F2, M2 = (np.asarray(copy.vertices), np.asarray(copy.faces), np.asarray(copy.markers))
    assert _by_triangle(V2, F2, M2) == _by_triangle(CUBE_V, CUBE_F, CUBE_MARKERS)
    assert mesh_io.write_mesh(cube, V2, F2, M2) in ('POSITIONS', 'REBUILT')
    back = mesh_io.read_mesh(cube)
    assert _by_triangle(back.vertices, back.faces, back.markers) == \
        _by_triangle(CUBE_V, CUBE_F, CUBE_MARKERS)


def test_subdivide_gives_every_child_its_parents_marker(cube):
    edit(cube, range(12), lambda: bpy.ops.mesh.subdivide(number_cuts=1))
    assert len(cube.data.polygons) == 48                  # 4 children per triangle
    assert hist(cube) == {0: 24, 5: 8, 7: 8, 9: 8}


def test_extrude_keeps_the_extruded_faces_marker(cube):
    edit(cube, [0, 1], lambda: bpy.ops.mesh.extrude_region_move(
        TRANSFORM_OT_translate={"value": (0, 0, -1)}))
    h = hist(cube)
    assert len(cube.data.polygons) == 16                  # 4 side quads
    assert h[5] == 2 and h[7] == 2                         # moved faces keep their marker
    # Blender copies the side quads' attributes from the neighbouring (not extruded) faces.
    assert sum(h.values()) - 12 == 4 and h[0] + h[9] == 6 + 2 + 4


def test_duplicate_copies_markers(cube):
    edit(cube, [0, 1, 6], lambda: bpy.ops.mesh.duplicate())
    assert hist(cube) == {0: 6, 5: 4, 7: 2, 9: 3}


def test_triangulate_and_poke_keep_markers(cube):
    edit(cube, [0, 1], lambda: bpy.ops.mesh.poke())
    assert hist(cube) == {0: 6, 5: 6, 7: 2, 9: 2}           # each poked triangle -> 3


def test_a_new_face_made_from_edges_is_unmarked(cube):
    # Documented: faces created from nothing (Fill / F, Grid Fill, ...) get marker 0.
    def action():
        bpy.ops.mesh.delete(type='ONLY_FACE')
        bpy.ops.object.mode_set(mode='OBJECT')
        sel = np.zeros(len(cube.data.vertices), dtype=bool)
        sel[list(CUBE_F[0])] = True
        cube.data.vertices.foreach_set("select", sel)
        bpy.ops.object.mode_set(mode='EDIT')
        bpy.ops.mesh.select_mode(type='VERT')
        bpy.ops.mesh.edge_face_add()
    edit(cube, [0, 1], action)
    assert hist(cube) == {0: 7, 7: 2, 9: 2}


def test_voxel_remesh_drops_the_markers_before_blender_4_1_and_carries_them_since(cube):
    # Documented: up to 4.0 the voxel remesher builds a new surface without face attributes; from
    # 4.1 on (Mesh.use_remesh_preserve_attributes, on by default) each new face takes the marker
    # of the old surface where it lies, so every marker value is still there, on about as much
    # area as before (5, 7 and 9 on one side of the cube each, 0 on the other three).
    cube.data.remesh_voxel_size = 0.25
    bpy.ops.object.voxel_remesh()
    if not getattr(cube.data, "use_remesh_preserve_attributes", False):
        assert mesh_io.MARKER_ATTRIBUTE not in cube.data.attributes
        return
    shares = {m: n / len(cube.data.polygons) for m, n in hist(cube).items()}
    assert set(shares) == {0, 5, 7, 9}
    for marker, cube_faces in {0: 3, 5: 1, 7: 1, 9: 1}.items():
        assert shares[marker] == pytest.approx(cube_faces / 6, abs=0.05)


@pytest.mark.parametrize("ext", ["ply", "obj"])
def test_markers_survive_writing_and_reading_a_file_through_pygamer(cube, tmp_path, ext):
    a = mesh_io.read_mesh(cube)
    path = tmp_path / f"cube.{ext}"
    pygamer.SurfaceMesh.from_arrays(a.vertices, a.faces, a.markers).write(str(path))
    back = pygamer.read(str(path))
    V, F, M = (np.asarray(back.vertices), np.asarray(back.faces), np.asarray(back.markers))
    assert _by_triangle(V, F, M) == _by_triangle(CUBE_V, CUBE_F, CUBE_MARKERS)
    target = add_object("back", CUBE_V, CUBE_F)
    mesh_io.write_mesh(target, V, F, M)
    got = mesh_io.read_mesh(target)
    assert _by_triangle(got.vertices, got.faces, got.markers) == \
        _by_triangle(CUBE_V, CUBE_F, CUBE_MARKERS)
