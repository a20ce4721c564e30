"""gamer.check_topology on generated meshes with known answers, its Edit-Mode selection and its
error paths (the mesh must be left exactly as it was)."""
import os

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, mesh_io
from blendgamer.topology_ops import GAMER_OT_check_topology
from helpers import CUBE_F, CUBE_V, add_object, grid, snapshot, two_cubes_sharing_a_vertex

pygamer = _pygamer.load()


def check(obj=None):
    if obj is not None:
        bpy.context.view_layer.objects.active = obj
    assert bpy.ops.gamer.check_topology() == {'FINISHED'}
    return bpy.context.active_object.gamer.topology


def selected(obj):
    me = obj.data
    v = np.empty(len(me.vertices), dtype=bool)
    me.vertices.foreach_get("select", v)
    e = np.empty(len(me.edges), dtype=bool)
    me.edges.foreach_get("select", e)
    f = np.empty(len(me.polygons), dtype=bool)
    me.polygons.foreach_get("select", f)
    return v, e, f


def test_operator_supports_undo_and_registers():
    assert GAMER_OT_check_topology.bl_options == {'REGISTER', 'UNDO'}
    assert hasattr(bpy.ops.gamer, "check_topology")


def test_cube_is_closed_manifold_oriented_with_euler_2():
    r = check(add_object("cube", CUBE_V, CUBE_F))
    assert r.checked and r.error == ""
    assert (r.n_vertices, r.n_edges, r.n_faces) == (8, 18, 12)
    assert r.components == 1
    assert r.closed and r.boundary_edges == 0
    assert r.manifold and r.nonmanifold_edges == 0 and r.nonmanifold_vertices == 0
    assert r.orientable and r.consistently_oriented and r.inconsistent_edges == 0
    assert r.euler_characteristic == 2
    assert r.mesh_name == "cube"


@pytest.mark.parametrize("n", [1, 3, 6])
def test_open_grid_has_4n_boundary_edges_and_euler_1(n):
    V, F = grid(n)
    r = check(add_object("grid", V, F))
    assert r.boundary_edges == 4 * n
    assert not r.closed
    assert r.euler_characteristic == 1          # a disk
    assert r.components == 1 and r.manifold and r.consistently_oriented


def test_two_cubes_sharing_a_vertex_have_one_bowtie_vertex():
    V, F = two_cubes_sharing_a_vertex()
    r = check(add_object("bowtie", V, F))
    assert r.nonmanifold_vertices == 1
    assert r.nonmanifold_edges == 0
    assert not r.manifold
    assert r.components == 1                    # connected through the shared vertex
    assert r.euler_characteristic == 15 - 36 + 24
    assert r.closed


def test_two_separate_cubes_are_two_components():
    V = np.concatenate([CUBE_V, CUBE_V + 3.0])
    F = np.concatenate([CUBE_F, CUBE_F + 8])
    r = check(add_object("pair", V, F))
    assert r.components == 2
    assert r.euler_characteristic == 4 and r.closed and r.manifold


def test_duplicate_face_is_counted_and_ignored():
    F = np.concatenate([CUBE_F, CUBE_F[3:4, [1, 2, 0]]])     # face 3 again, rotated
    r = check(add_object("dup", CUBE_V, F))
    assert r.duplicate_faces == 1
    assert r.n_faces == 12 and r.closed and r.manifold and r.euler_characteristic == 2


def test_flipped_face_is_inconsistent_on_its_three_edges():
    F = CUBE_F.copy()
    F[4] = F[4][::-1]
    r = check(add_object("flipped", CUBE_V, F))
    assert not r.consistently_oriented
    assert r.orientable                          # flipping it back fixes it
    assert r.inconsistent_edges == 3
    assert r.closed and r.euler_characteristic == 2


def test_fin_edge_is_nonmanifold():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    r = check(add_object("fin", V, [(0, 1, 2), (1, 0, 3), (0, 1, 4)]))
    assert r.nonmanifold_edges == 1
    assert not r.manifold


def test_ngon_count_is_reported():
    V, Q = grid(3, quads=True)
    r = check(add_object("quads", V, Q))
    assert r.n_triangulated == 9
    assert r.n_faces == 18 and r.boundary_edges == 12


def test_operator_agrees_with_the_library_call():
    V, F = two_cubes_sharing_a_vertex()
    obj = add_object("bowtie", V, F)
    r = check(obj)
    topo = pygamer.SurfaceMesh.from_arrays(V, F).topology()
    assert r.n_edges == topo["n_edges"]
    assert r.nonmanifold_vertices == len(topo["nonmanifold_vertices"])
    assert r.euler_characteristic == topo["euler_characteristic"]


def test_object_mode_check_changes_no_selection():
    V, F = grid(3)
    obj = add_object("grid", V, F)
    before = snapshot(obj)
    check(obj)
    assert snapshot(obj) == before


def test_edit_mode_selects_exactly_the_boundary_of_a_grid():
    n = 4
    V, F = grid(n)
    obj = add_object("grid", V, F)
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    check(obj)
    assert obj.mode == 'EDIT'
    assert tuple(bpy.context.tool_settings.mesh_select_mode) == (False, True, False)
    bpy.ops.object.mode_set(mode='OBJECT')
    vsel, esel, fsel = selected(obj)
    on_border = (V[:, 0] == 0) | (V[:, 0] == n) | (V[:, 1] == 0) | (V[:, 1] == n)
    assert np.array_equal(vsel, on_border)
    ev = mesh_io.edge_vertices(obj)
    # Independent: a grid edge is on the boundary iff both ends lie on the same border line.
    a, b = V[ev[:, 0]], V[ev[:, 1]]
    same_line = ((a[:, 0] == b[:, 0]) & np.isin(a[:, 0], [0, n])) | \
                ((a[:, 1] == b[:, 1]) & np.isin(a[:, 1], [0, n]))
    assert esel.sum() == 4 * n
    assert np.array_equal(esel, same_line)
    assert not fsel.any()


def test_edit_mode_does_not_select_hidden_elements():
    n = 2
    V, F = grid(n)
    obj = add_object("grid", V, F)
    hidden = np.zeros(len(V), dtype=bool)
    hidden[0] = True                              # a corner: on the boundary
    obj.data.vertices.foreach_set("hide", hidden)
    ev = mesh_io.edge_vertices(obj)
    ehidden = (ev == 0).any(axis=1)
    obj.data.edges.foreach_set("hide", ehidden)
    bpy.ops.object.mode_set(mode='EDIT')
    check(obj)
    bpy.ops.object.mode_set(mode='OBJECT')
    vsel, esel, _ = selected(obj)
    assert not vsel[0] and not esel[ehidden].any()
    assert vsel.sum() == 4 * n - 1               # the other border vertices
    assert esel.sum() == 4 * n - 2               # the two border edges at the corner are hidden
    assert obj.gamer.topology.boundary_edges == 4 * n   # the count is of the whole mesh


def test_edit_mode_selects_the_bowtie_vertex():
    V, F = two_cubes_sharing_a_vertex()
    obj = add_object("bowtie", V, F)
    bpy.ops.object.mode_set(mode='EDIT')
    check(obj)
    assert tuple(bpy.context.tool_settings.mesh_select_mode) == (True, False, False)
    bpy.ops.object.mode_set(mode='OBJECT')
    vsel, esel, _ = selected(obj)
    assert list(np.flatnonzero(vsel)) == [6]     # (1,1,1), where the cubes touch
    assert np.allclose(V[6], 1.0)
    assert not esel.any()


def test_edit_mode_selects_the_flipped_face_edges():
    F = CUBE_F.copy()
    F[4] = F[4][::-1]
    obj = add_object("flipped", CUBE_V, F)
    bpy.ops.object.mode_set(mode='EDIT')
    check(obj)
    bpy.ops.object.mode_set(mode='OBJECT')
    vsel, esel, _ = selected(obj)
    assert sorted(np.flatnonzero(vsel)) == sorted(set(F[4]))
    ev = mesh_io.edge_vertices(obj)
    sel_pairs = {tuple(sorted(p)) for p in ev[esel]}
    f = F[4]
    assert sel_pairs == {tuple(sorted((f[i], f[(i + 1) % 3]))) for i in range(3)}


def test_select_offenders_off_leaves_selection():
    V, F = grid(2)
    obj = add_object("grid", V, F)
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='DESELECT')
    assert bpy.ops.gamer.check_topology(select_offenders=False) == {'FINISHED'}
    bpy.ops.object.mode_set(mode='OBJECT')
    vsel, esel, _ = selected(obj)
    assert not vsel.any() and not esel.any()
    assert obj.gamer.topology.boundary_edges == 8


# ---- error paths: ERROR report, CANCELLED, mesh untouched ------------------------------------

def test_not_a_mesh_is_an_error():
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.view_layer.objects.active = cam
    with pytest.raises(RuntimeError, match="'Cam' is a camera, not a mesh"):
        bpy.ops.gamer.check_topology()
    assert cam.gamer.topology.error.endswith("not a mesh")
    assert not cam.gamer.topology.checked


def test_no_active_object_fails_poll():
    assert bpy.context.active_object is None
    assert not bpy.ops.gamer.check_topology.poll()


def test_empty_mesh_is_an_error_and_untouched():
    obj = add_object("empty", np.zeros((3, 3)), [])
    before = snapshot(obj)
    with pytest.raises(RuntimeError, match="has no faces"):
        bpy.ops.gamer.check_topology()
    assert snapshot(obj) == before
    assert "has no faces" in obj.gamer.topology.error


@pytest.mark.skipif(bpy.app.version >= (5, 0, 0), reason="Blender 5.0 hangs (its BMesh normal "
                    "calculation loops) entering Edit Mode on a face that repeats a vertex")
def test_pygamer_error_leaves_the_mesh_untouched_in_edit_mode():
    # A face that repeats a vertex (Blender allows it before validate()); pygamer refuses it.
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)
    obj = add_object("degenerate", V, [(0, 1, 2), (1, 1, 3)])
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.object.mode_set(mode='OBJECT')
    before = snapshot(obj)
    bpy.ops.object.mode_set(mode='EDIT')
    with pytest.raises(RuntimeError, match="Check Topology: .*face"):
        bpy.ops.gamer.check_topology()
    assert obj.mode == 'EDIT'
    bpy.ops.object.mode_set(mode='OBJECT')
    assert snapshot(obj) == before
    assert obj.gamer.topology.error


def test_rejected_ngons_are_an_error_and_untouched():
    V, Q = grid(2, quads=True)
    obj = add_object("quads", V, Q)
    before = snapshot(obj)
    with pytest.raises(RuntimeError, match="more than 3 corners"):
        bpy.ops.gamer.check_topology(ngon_handling='REJECT')
    assert snapshot(obj) == before


def test_error_clears_a_previous_result():
    obj = add_object("cube", CUBE_V, CUBE_F)
    check(obj)
    assert obj.gamer.topology.checked
    with pytest.raises(RuntimeError):
        obj.data.attributes.new(mesh_io.MARKER_ATTRIBUTE, 'FLOAT', 'POINT')
        bpy.ops.gamer.check_topology()
    assert not obj.gamer.topology.checked and "FACE domain" in obj.gamer.topology.error


# ---- real data (shared/data/test_meshes, counts from its README) ----------------------------

def import_obj(path):
    bpy.ops.wm.obj_import(filepath=path)
    obj = bpy.context.selected_objects[0]
    bpy.context.view_layer.objects.active = obj
    return obj


def test_suzanne_quads_are_triangulated_and_open(data_dir):
    obj = import_obj(os.path.join(data_dir, "test_meshes", "classic", "suzanne.obj"))
    r = check(obj)
    assert r.n_vertices == 507
    assert r.n_triangulated == 468            # README: 468 quads + 32 triangles
    tris = mesh_io.read_mesh(obj).faces
    assert len(tris) == 2 * 468 + 32
    # Independent count of repeated vertex triples (triangulating a quad can duplicate a triangle).
    _, counts = np.unique(np.sort(tris, axis=1), axis=0, return_counts=True)
    assert r.duplicate_faces == int((counts - 1).sum()) == 1
    assert r.n_faces == len(tris) - r.duplicate_faces
    assert r.components == 3 and not r.closed


def test_cow_has_one_pinched_vertex(data_dir):
    obj = import_obj(os.path.join(data_dir, "test_meshes", "classic", "cow.obj"))
    r = check(obj)
    assert (r.n_vertices, r.n_faces) == (2903, 5804)
    assert r.closed and r.nonmanifold_vertices == 1 and r.nonmanifold_edges == 0
    assert r.euler_characteristic == 1


def test_beetle_nonmanifold_edges_and_holes(data_dir):
    obj = import_obj(os.path.join(data_dir, "test_meshes", "classic", "beetle.obj"))
    r = check(obj)
    assert (r.n_vertices, r.n_faces) == (1148, 2053)      # README counts
    assert r.nonmanifold_edges == 47 and r.boundary_edges == 296
    assert not r.manifold and not r.closed


def test_rocker_arm_is_a_closed_genus_1_surface(data_dir):
    obj = import_obj(os.path.join(data_dir, "test_meshes", "classic", "rocker-arm.obj"))
    r = check(obj)
    assert (r.n_vertices, r.n_faces) == (10044, 20088)
    assert r.closed and r.manifold and r.consistently_oriented and r.components == 1
    assert r.euler_characteristic == 0                     # 2 - 2g with genus 1
