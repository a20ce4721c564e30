"""gamer.add_enclosing_domain (Tetrahedralization panel) in headless Blender."""
import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, mesh_io
from helpers import check_closed_oriented, np_markers, scene_snapshot


def _ball_object(name, location, marker=0, radius=4):
    z, y, x = np.mgrid[0:14, 0:14, 0:14]
    mask = np.sqrt((x - 6.5) ** 2 + (y - 6.5) ** 2 + (z - 6.5) ** 2) < radius
    mesh, _ = _pygamer.load().volume_surface(mask.astype(np.float32), "mask", marker=marker)
    obj = mesh_io.new_object(name, mesh.vertices, mesh.faces,
                             mesh.markers if marker else None)
    obj.location = location
    obj.scale = (1.0, 2.0, 1.0)
    bpy.context.view_layer.update()
    return obj


def _select(*objects):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objects:
        o.select_set(True)
    bpy.context.view_layer.objects.active = objects[0]


def test_box_contains_both_objects_in_world_coordinates_with_margin():
    a = _ball_object("A", (0, 0, 0), marker=3)
    b = _ball_object("B", (30, -10, 5))
    _select(a, b)
    def mean_edge(arr):
        e = np.concatenate([arr.faces[:, [0, 1]], arr.faces[:, [1, 2]], arr.faces[:, [2, 0]]])
        return np.linalg.norm(arr.vertices[e[:, 0]] - arr.vertices[e[:, 1]], axis=1).mean()
    target = np.mean([mean_edge(mesh_io.read_mesh(o, world=True)) for o in (a, b)])
    assert bpy.ops.gamer.add_enclosing_domain(shape='BOX', relative=False, margin=2.5,
                                              edge_length=target) == {'FINISHED'}
    box = bpy.context.active_object
    assert box.name == "Enclosing Box" and box not in (a, b)
    arrays, vol = check_closed_oriented(box)
    world = np.vstack([mesh_io.read_mesh(o, world=True).vertices for o in (a, b)])
    lo, hi = world.min(0), world.max(0)
    assert np.allclose(arrays.vertices.min(0), lo - 2.5, atol=1e-4)
    assert np.allclose(arrays.vertices.max(0), hi + 2.5, atol=1e-4)
    assert vol == pytest.approx(np.prod(hi - lo + 5.0), rel=1e-4)
    # Its own marker: one more than the largest on the enclosed objects (A has 3).
    assert set(np.unique(np_markers(box))) == {4}
    assert [(bd.name, bd.marker) for bd in box.gamer.boundaries] == [("Enclosing Domain", 4)]
    assert box.gamer.schema_version >= 1
    # The explicit edge length, the enclosed surfaces' (15 % as the core promises).
    assert mean_edge(arrays) == pytest.approx(target, rel=0.2)
    # The enclosed objects are unchanged.
    assert set(np.unique(np_markers(a))) == {3}


def _cube_object(name, size, cuts):
    """An axis-aligned cube of the given side centred at the origin, each face cut into
    (cuts + 1)^2 squares, triangulated."""
    import bmesh
    bm = bmesh.new()
    bmesh.ops.create_cube(bm, size=size)
    if cuts:
        bmesh.ops.subdivide_edges(bm, edges=bm.edges[:], cuts=cuts, use_grid_fill=True)
    bmesh.ops.triangulate(bm, faces=bm.faces[:])
    me = bpy.data.meshes.new(name)
    bm.to_mesh(me)
    bm.free()
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def _box_faces(side, edge):
    """Triangles of a cube domain of this side for a target edge (enclosing_domain.h: squares
    of side edge / 1.138, as many per side as fit to the nearest integer, two triangles each)."""
    n = max(1, round(side / (edge / 1.138)))
    return 6 * n * n * 2


def test_automatic_edge_length_splits_the_longest_side_into_20_edges():
    # A fine surface (0.5 squares, mean edge ~0.57) in a 20-wide box: edge 20 / 20 = 1, not 0.57.
    fine = _cube_object("Fine", 10.0, cuts=19)
    _select(fine)
    assert bpy.ops.gamer.add_enclosing_domain(relative=False, margin=5.0) == {'FINISHED'}
    box = bpy.context.active_object
    assert len(box.data.polygons) == _box_faces(20.0, 1.0) == 6348
    # An explicit edge length still wins.
    _select(fine)
    assert bpy.ops.gamer.add_enclosing_domain(relative=False, margin=5.0, edge_length=4.0) \
        == {'FINISHED'}
    assert len(bpy.context.active_object.data.polygons) == _box_faces(20.0, 4.0) == 432


def test_automatic_edge_length_is_never_finer_than_the_surface():
    # 12 triangles of a 10 cube: mean edge (12 x 10 + 6 x 10 sqrt 2) / 18 = 11.38 > 20 / 20.
    coarse = _cube_object("Coarse", 10.0, cuts=0)
    assert len(coarse.data.polygons) == 12
    _select(coarse)
    assert bpy.ops.gamer.add_enclosing_domain(relative=True, margin=0.5) == {'FINISHED'}
    assert len(bpy.context.active_object.data.polygons) == _box_faces(20.0, 11.38) == 48


def test_sphere_with_relative_margin_and_explicit_marker():
    a = _ball_object("A", (0, 0, 0))
    b = _ball_object("B", (12, 3, 0))
    _select(a, b)
    assert bpy.ops.gamer.add_enclosing_domain(shape='SPHERE', relative=True, margin=0.2,
                                              auto_marker=False, marker=9) == {'FINISHED'}
    sphere = bpy.context.active_object
    arrays, _ = check_closed_oriented(sphere)
    world = np.vstack([mesh_io.read_mesh(o, world=True).vertices for o in (a, b)])
    margin = 0.2 * (world.max(0) - world.min(0)).max()
    centre = arrays.vertices.mean(0)        # a geodesic sphere's vertices average to its centre
    r_in = np.linalg.norm(world - centre, axis=1).max()
    assert np.linalg.norm(arrays.vertices - centre, axis=1).min() >= r_in + margin - 1e-3
    assert set(np.unique(np_markers(sphere))) == {9}


def test_errors_leave_the_scene_unchanged():
    a = _ball_object("A", (0, 0, 0))
    _select(a)
    before = scene_snapshot()
    with pytest.raises(RuntimeError, match="marker 0 means unmarked"):
        bpy.ops.gamer.add_enclosing_domain(auto_marker=False, marker=0)
    assert scene_snapshot() == before
    empty = bpy.data.objects.new("Empty", bpy.data.meshes.new("Empty"))
    bpy.context.scene.collection.objects.link(empty)
    _select(empty)
    before = scene_snapshot()
    with pytest.raises(RuntimeError, match="'Empty' has no faces"):
        bpy.ops.gamer.add_enclosing_domain()
    assert scene_snapshot() == before
    _select(a)
    a.select_set(False)
    assert not bpy.ops.gamer.add_enclosing_domain.poll()


def test_refused_in_a_file_of_a_newer_add_on():
    from blendgamer import metadata
    a = _ball_object("A", (0, 0, 0))
    _select(a)
    assert bpy.ops.gamer.add_enclosing_domain.poll()
    metadata._state["newer"] = "this file was written by a newer GAMer add-on"
    try:
        assert not bpy.ops.gamer.add_enclosing_domain.poll()
        with pytest.raises(RuntimeError):
            bpy.ops.gamer.add_enclosing_domain()
    finally:
        metadata._state["newer"] = None
    assert "Enclosing Box" not in bpy.data.objects
