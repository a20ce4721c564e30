"""blendgamer.mesh_io: Blender mesh object <-> numpy arrays."""
import bpy
import mathutils
import numpy as np
import pytest

from blendgamer import mesh_io
from helpers import CUBE_F, CUBE_V, add_object, grid, signed_volume


def random_mesh(seed=1, n=50):
    rng = np.random.default_rng(seed)
    # float32-representable coordinates, so the float64 arrays must come back bit-exact.
    V = rng.normal(size=(n, 3)).astype(np.float32).astype(np.float64)
    F = np.array([rng.choice(n, 3, replace=False) for _ in range(2 * n)], dtype=np.int32)
    return V, F


def test_cube_winding_is_outward():
    # The generated cube is the reference for every other test: +1 volume means outward winding.
    assert signed_volume(CUBE_V, CUBE_F) == pytest.approx(1.0)


def test_read_gives_positions_faces_and_default_markers_exactly():
    V, F = random_mesh()
    obj = add_object("rand", V, F)
    a = mesh_io.read_mesh(obj)
    assert a.vertices.dtype == np.float64 and a.vertices.shape == V.shape
    assert np.array_equal(a.vertices, V)
    assert a.faces.dtype == np.int32 and np.array_equal(a.faces, F)
    assert a.markers.dtype == np.int32 and not a.markers.any()
    assert a.n_triangulated == 0 and a.n_polygons == len(F)
    assert np.array_equal(a.face_polygon, np.arange(len(F)))


def test_round_trip_rebuild_is_bit_exact_with_markers():
    V, F = random_mesh(2)
    obj = add_object("target", CUBE_V, CUBE_F)
    markers = np.arange(len(F), dtype=np.int32) % 5 - 2   # includes negative markers
    assert mesh_io.write_mesh(obj, V, F, markers) == 'REBUILT'
    a = mesh_io.read_mesh(obj)
    assert np.array_equal(a.vertices, V)
    assert np.array_equal(a.faces, F)
    assert np.array_equal(a.markers, markers)
    attr = obj.data.attributes[mesh_io.MARKER_ATTRIBUTE]
    assert (attr.domain, attr.data_type) == ('FACE', 'INT')
    # Edges were computed: a valid mesh (Blender's own validator changes nothing).
    assert obj.data.validate(verbose=False) is False
    assert len(obj.data.edges) > 0


def test_positions_only_update_keeps_other_attributes_and_uvs():
    obj = add_object("cube", CUBE_V, CUBE_F)
    me = obj.data
    weights = me.attributes.new("my_weight", 'FLOAT', 'POINT')
    w = np.linspace(0.0, 1.0, len(me.vertices), dtype=np.float32)
    weights.data.foreach_set("value", w)
    uv = me.uv_layers.new(name="UVMap")
    uvs = np.random.default_rng(0).random(len(me.loops) * 2).astype(np.float32)
    uv.data.foreach_set("uv", uvs)
    moved = CUBE_V * 2.5 + 0.25
    assert mesh_io.write_mesh(obj, moved, CUBE_F) == 'POSITIONS'
    me = obj.data
    back = np.empty(len(me.vertices), dtype=np.float32)
    me.attributes["my_weight"].data.foreach_get("value", back)
    assert np.array_equal(back, w)
    uv_back = np.empty(len(me.loops) * 2, dtype=np.float32)
    me.uv_layers["UVMap"].data.foreach_get("uv", uv_back)
    assert np.array_equal(uv_back, uvs)
    assert np.array_equal(mesh_io.read_mesh(obj).vertices, moved)


def test_changed_topology_rebuilds():
    obj = add_object("cube", CUBE_V, CUBE_F)
    obj.data.attributes.new("my_weight", 'FLOAT', 'POINT')
    F = CUBE_F[:-2]
    assert mesh_io.write_mesh(obj, CUBE_V, F) == 'REBUILT'
    assert len(obj.data.polygons) == 10
    assert np.array_equal(mesh_io.read_mesh(obj).faces, F)


def test_world_coordinates_apply_matrix_world_and_invert_on_write():
    obj = add_object("cube", CUBE_V, CUBE_F)
    obj.location = (1.0, -2.0, 3.0)
    obj.rotation_euler = (0.3, 0.2, 1.1)
    obj.scale = (2.0, 0.5, 1.5)
    bpy.context.view_layer.update()
    a = mesh_io.read_mesh(obj, world=True)
    # Independent: mathutils' own matrix-vector product on each vertex.
    expect = np.array([tuple(obj.matrix_world @ mathutils.Vector(v)) for v in CUBE_V])
    assert np.allclose(a.vertices, expect, atol=1e-6)
    assert a.world
    local = mesh_io.read_mesh(obj)
    assert np.array_equal(local.vertices, CUBE_V)
    # Writing world coordinates back stores the same local coordinates (to float32 rounding).
    assert mesh_io.write_mesh(obj, a.vertices, a.faces, world=True) == 'POSITIONS'
    assert np.allclose(mesh_io.read_mesh(obj).vertices, CUBE_V, atol=1e-6)


def test_ngons_are_triangulated_with_polygon_markers():
    n = 4
    V, Q = grid(n, quads=True)
    obj = add_object("quads", V, Q)
    poly_markers = (np.arange(len(Q)) % 3 + 1).astype(np.int32)
    attr = obj.data.attributes.new(mesh_io.MARKER_ATTRIBUTE, 'INT', 'FACE')
    attr.data.foreach_set("value", poly_markers)
    a = mesh_io.read_mesh(obj)
    assert a.n_triangulated == n * n
    assert a.faces.shape == (2 * n * n, 3)
    assert np.array_equal(np.bincount(a.face_polygon), np.full(n * n, 2))
    assert np.array_equal(a.markers, poly_markers[a.face_polygon])
    # Each triangle uses corners of its own quad and keeps the quad's winding (+z normal).
    for t, p in zip(a.faces, a.face_polygon):
        assert set(t) <= set(Q[p])
    e1 = V[a.faces[:, 1]] - V[a.faces[:, 0]]
    e2 = V[a.faces[:, 2]] - V[a.faces[:, 0]]
    assert np.all(np.cross(e1, e2)[:, 2] > 0)
    # The same total area as the quads (n*n unit squares).
    assert 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1).sum() == pytest.approx(n * n)


def test_mixed_ngon_count_counts_only_big_polygons():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [3, 1, 0], [2, 2, 0],
                  [1, 2, 0]], dtype=float)
    obj = add_object("mixed", V, [(0, 1, 2, 3), (1, 4, 2), (4, 5, 6, 7, 2)])
    a = mesh_io.read_mesh(obj)
    assert a.n_triangulated == 2
    assert len(a.faces) == 2 + 1 + 3
    assert mesh_io.ngon_count(obj) == 2


def test_ngons_rejected_by_option_with_clear_message():
    V, Q = grid(2, quads=True)
    obj = add_object("quads", V, Q)
    with pytest.raises(mesh_io.MeshIOError, match=r"'quads' has 4 polygon\(s\) with more than 3 "
                       r"corners \(first: polygon 0 with 4 corners\)"):
        mesh_io.read_mesh(obj, triangulate=False)


def test_selection_masks():
    V, F = grid(3)
    obj = add_object("grid", V, F)
    me = obj.data
    vsel = np.zeros(len(me.vertices), dtype=bool)
    vsel[[0, 5, 7]] = True
    fsel = np.zeros(len(me.polygons), dtype=bool)
    fsel[[1, 4]] = True
    mesh_io.write_selection(obj, vertex_mask=vsel, face_mask=fsel)
    a = mesh_io.read_mesh(obj)
    assert np.array_equal(a.vertex_selection, vsel)
    assert np.array_equal(a.face_selection, fsel)
    with pytest.raises(mesh_io.MeshIOError, match=r"vertex mask for 'grid' must have shape"):
        mesh_io.write_selection(obj, vertex_mask=np.ones(3, dtype=bool))


def test_edit_mode_read_sees_edits_and_write_is_refused():
    obj = add_object("cube", CUBE_V, CUBE_F)
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.transform.translate(value=(0.0, 0.0, 1.0))
    a = mesh_io.read_mesh(obj)
    assert np.allclose(a.vertices[:, 2], CUBE_V[:, 2] + 1.0)
    with pytest.raises(mesh_io.MeshIOError, match="in Edit Mode"):
        mesh_io.write_mesh(obj, CUBE_V, CUBE_F)
    bpy.ops.object.mode_set(mode='OBJECT')


def test_errors_name_the_object():
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    with pytest.raises(mesh_io.MeshIOError, match="'Cam' is a camera, not a mesh"):
        mesh_io.read_mesh(cam)
    with pytest.raises(mesh_io.MeshIOError, match="no object"):
        mesh_io.read_mesh(None)
    obj = add_object("cube", CUBE_V, CUBE_F)
    with pytest.raises(mesh_io.MeshIOError, match=r"shape \(n,3\)"):
        mesh_io.write_mesh(obj, CUBE_V[:, :2], CUBE_F)
    with pytest.raises(mesh_io.MeshIOError, match="outside 0..7"):
        mesh_io.write_mesh(obj, CUBE_V, CUBE_F + 1)
    with pytest.raises(mesh_io.MeshIOError, match="NaN"):
        mesh_io.write_mesh(obj, np.full((8, 3), np.nan), CUBE_F)
    with pytest.raises(mesh_io.MeshIOError, match=r"markers for 'cube' must be an integer array "
                       r"of shape \(12,\)"):
        mesh_io.write_mesh(obj, CUBE_V, CUBE_F, markers=np.zeros(3, dtype=np.int32))
    # A failed write changed nothing.
    assert np.array_equal(mesh_io.read_mesh(obj).vertices, CUBE_V)


def test_marker_attribute_of_wrong_type_is_an_error():
    obj = add_object("cube", CUBE_V, CUBE_F)
    obj.data.attributes.new(mesh_io.MARKER_ATTRIBUTE, 'FLOAT', 'POINT')
    with pytest.raises(mesh_io.MeshIOError, match="must be INT on the FACE domain"):
        mesh_io.read_mesh(obj)


def test_edge_indices_finds_blender_edges_by_vertex_pair():
    obj = add_object("cube", CUBE_V, CUBE_F)
    ev = mesh_io.edge_vertices(obj)
    want = [ev[3][::-1], ev[10]]               # either vertex order
    assert list(mesh_io.edge_indices(obj, want)) == [3, 10]
    assert len(mesh_io.edge_indices(obj, [[0, 6]])) == 0    # the diagonal 0-6 is no edge


def test_writing_back_a_triangulated_ngon_mesh_keeps_the_ngons_when_markers_agree():
    n = 3
    V, Q = grid(n, quads=True)
    obj = add_object("quads", V, Q)
    a = mesh_io.read_mesh(obj)
    per_poly = (np.arange(n * n) + 10).astype(np.int32)
    assert mesh_io.write_mesh(obj, a.vertices + 1.0, a.faces, per_poly[a.face_polygon]) == \
        'POSITIONS'
    assert len(obj.data.polygons) == n * n                   # still quads
    assert np.array_equal(mesh_io.read_markers(obj.data), per_poly)
    assert np.array_equal(mesh_io.read_mesh(obj).vertices, V + 1.0)
    # Triangles of one quad with different markers cannot be stored on the quad: rebuild.
    split = np.arange(len(a.faces), dtype=np.int32)
    assert mesh_io.write_mesh(obj, a.vertices, a.faces, split) == 'REBUILT'
    assert len(obj.data.polygons) == 2 * n * n
    assert np.array_equal(mesh_io.read_mesh(obj).markers, split)


def test_color_attribute_is_made_kept_or_replaced_by_its_type_and_domain():
    obj = add_object("cube", CUBE_V, CUBE_F)
    me = obj.data
    made = mesh_io.color_attribute(me, "paint", 'BYTE_COLOR', 'CORNER')
    assert (made.domain, made.data_type, len(made.data)) == ('CORNER', 'BYTE_COLOR', 36)
    made.data[0].color = (0.0, 1.0, 0.0, 1.0)
    kept = mesh_io.color_attribute(me, "paint", 'BYTE_COLOR', 'CORNER')
    assert tuple(kept.data[0].color) == pytest.approx((0.0, 1.0, 0.0, 1.0))     # the same layer
    replaced = mesh_io.color_attribute(me, "paint", 'FLOAT_COLOR', 'POINT')
    assert (replaced.domain, replaced.data_type, len(replaced.data)) == ('POINT', 'FLOAT_COLOR', 8)
    assert [a.name for a in me.color_attributes].count("paint") == 1
