"""gamer.repair_self_intersections ("Repair Self-Intersections") gives the same result as the
pygamer call (tangled bouton, a pierced sphere with markers), reports the intersecting pairs before
and after, selects what is left in Edit Mode, shows in the conditioning panel, and leaves the mesh
exactly as it was on failure and cancellation."""
import os
import types

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, mesh_io, panels
from blendgamer.repair_ops import GAMER_OT_repair_self_intersections
from helpers import (LayoutRecorder, add_object, expect_cancelled_at_second_progress, expect_same,
                     icosphere, info_lines, library_result, snapshot)

pygamer = _pygamer.load()


def pierced_sphere(remove_face=None, flip_face=None):
    """Icosphere (level 3) whose top vertex is pushed through the bottom; markers 1 above z = 0,
    2 below. remove_face: a face left out (a hole); flip_face: a face wound the other way."""
    V, F = icosphere(3)
    tip = int(np.argmax(V[:, 2]))
    V[tip] = (0, 0, -1.3)
    M = np.where(V[F].mean(axis=1)[:, 2] > 0, 1, 2)
    if remove_face is not None:
        F, M = np.delete(F, remove_face, axis=0), np.delete(M, remove_face)
    if flip_face is not None:
        F[flip_face] = F[flip_face][::-1]
    obj = add_object("pierced", V, F)
    mesh_io.write_mesh(obj, mesh_io.read_mesh(obj).vertices, F, M)
    return obj


def test_operator_supports_undo_and_its_defaults_are_pygamers():
    assert GAMER_OT_repair_self_intersections.bl_options == {'REGISTER', 'UNDO'}
    o = pygamer.RepairIntersectionsOptions()
    props = bpy.ops.gamer.repair_self_intersections.get_rna_type().properties
    assert (props["rings"].default, props["max_iterations"].default) == (o.rings, o.max_iterations)
    assert props["pleat_angle"].default == pytest.approx(o.pleat_angle)


def test_bouton_equals_pygamer_and_reports_pairs_before_and_after(data_dir, capfd):
    mesh = pygamer.read(os.path.join(data_dir, "cell_meshes/bouton_1_scholl.obj"))
    obj = add_object("bouton", mesh.vertices, mesh.faces)
    V, F, M, stats = library_result(obj, pygamer.repair_self_intersections)
    assert stats["pairs_before"] > 0 and stats["pairs_after"] == 0
    capfd.readouterr()
    assert bpy.ops.gamer.repair_self_intersections() == {'FINISHED'}
    expect_same(obj, V, F, M)
    lines = info_lines(capfd)
    assert lines[-1].startswith(f"Repair Self-Intersections 'bouton': {stats['pairs_before']} -> 0 intersecting "
                                f"pairs, {stats['faces_removed']} faces removed, {stats['faces_added']} added "
                                f"({stats['holes_filled']} holes filled), volume ")


def test_markers_carried_through(capfd):
    obj = pierced_sphere()
    V, F, M, stats = library_result(obj, pygamer.repair_self_intersections)
    assert stats["pairs_after"] == 0
    assert bpy.ops.gamer.repair_self_intersections() == {'FINISHED'}
    expect_same(obj, V, F, M)
    assert set(np.unique(M)) == {1, 2}          # each cut region lay in one marker


def test_edit_mode_selects_what_is_left(data_dir, capfd):
    # One round without extra rings leaves some of d001's tangles (the default removes them all).
    mesh = pygamer.read(os.path.join(data_dir, "cell_meshes/d001_dendrite.obj"))
    obj = add_object("d001", mesh.vertices, mesh.faces)
    V, F, M, stats = library_result(obj, pygamer.repair_self_intersections, max_iterations=1, rings=0)
    assert len(stats["faces_left"]) > 0
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    capfd.readouterr()
    assert bpy.ops.gamer.repair_self_intersections(max_iterations=1, rings=0, verbose=True) == {'FINISHED'}
    assert obj.mode == 'EDIT'
    bpy.ops.object.mode_set(mode='OBJECT')
    expect_same(obj, V, F, M)
    sel = mesh_io.read_mesh(obj).vertex_selection
    assert np.array_equal(np.flatnonzero(sel), np.unique(F[stats["faces_left"]]))
    lines = info_lines(capfd)
    assert f"Repair Self-Intersections: 1 iteration, faces {stats['faces_before']} -> {stats['faces_after']}" in lines
    assert lines[-1].startswith(f"Repair Self-Intersections 'd001': {stats['pairs_before']} -> {stats['pairs_after']} "
                                "intersecting pairs")


def test_failure_reports_the_error_and_leaves_the_mesh_untouched():
    obj = pierced_sphere(remove_face=200)
    before = snapshot(obj)
    with pytest.raises(RuntimeError, match=r"Repair Self-Intersections: repair_self_intersections: the input is not "
                                           r"closed: 3 boundary edges .*; fill its holes first "
                                           r"\(Surface Mesh Conditioning > Fill Holes\)$"):
        bpy.ops.gamer.repair_self_intersections()
    assert snapshot(obj) == before


def test_inconsistent_winding_is_refused_with_the_blender_way_to_fix_it():
    obj = pierced_sphere(flip_face=200)
    before = snapshot(obj)
    with pytest.raises(RuntimeError, match=r"Repair Self-Intersections: repair_self_intersections: the input is not "
                                           r"consistently oriented: 3 edges .*; make the normals consistent first "
                                           r"\(Edit Mode: Mesh > Normals > Recalculate Outside, or Smooth with Fix "
                                           r"Orientation First\)$"):
        bpy.ops.gamer.repair_self_intersections()
    assert snapshot(obj) == before


def test_cancel_leaves_the_mesh_untouched(monkeypatch, capfd):
    obj = pierced_sphere()
    expect_cancelled_at_second_progress(monkeypatch, capfd, obj, "repair_self_intersections")


def test_the_conditioning_panel_shows_the_operator():
    log = []
    panels.GAMER_PT_surface_conditioning.draw(types.SimpleNamespace(layout=LayoutRecorder(log)), bpy.context)
    assert ("operator", ("gamer.repair_self_intersections",)) in [(n, a) for n, a, k in log]


def test_clean_mesh_keeps_its_geometry_bit_for_bit():
    V, F = icosphere(3)
    obj = add_object("clean", V, F)
    before = snapshot(obj)
    assert bpy.ops.gamer.repair_self_intersections() == {'FINISHED'}
    after = snapshot(obj)
    assert after[:4] == before[:4]               # coordinates, loops, edges, selection
    # Like every conditioning operator it writes the marker attribute back (all unmarked here).
    assert not mesh_io.read_mesh(obj).markers.any()
