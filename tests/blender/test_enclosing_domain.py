"""gamer.add_enclosing_domain (Tetrahedralization panel) in headless Blender."""
import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, mesh_io
from import_checks import check_closed_oriented, np_markers, scene_snapshot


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
    assert bpy.ops.gamer.add_enclosing_domain(shape='BOX', relative=False, margin=2.5) \
        == {'FINISHED'}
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
    # Edge length matches the enclosed surfaces (world coordinates; 15 % as the core promises).
    def mean_edge(arr):
        e = np.concatenate([arr.faces[:, [0, 1]], arr.faces[:, [1, 2]], arr.faces[:, [2, 0]]])
        return np.linalg.norm(arr.vertices[e[:, 0]] - arr.vertices[e[:, 1]], axis=1).mean()
    target = np.mean([mean_edge(mesh_io.read_mesh(o, world=True)) for o in (a, b)])
    assert mean_edge(arrays) == pytest.approx(target, rel=0.2)
    # The enclosed objects are unchanged.
    assert set(np.unique(np_markers(a))) == {3}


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
