"""gamer.coarsen_dense / coarsen_flat / fill_holes give the same result as the pygamer calls, in
Object Mode (whole mesh) and Edit Mode (selection), carry markers, select what they are asked to,
and leave the mesh exactly as it was on failure."""
import os
import sys

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, mesh_io
from blendgamer.coarsen_ops import GAMER_OT_coarsen_dense, GAMER_OT_coarsen_flat, GAMER_OT_fill_holes
from helpers import (add_object, default, drawn_redo_panel, expect_cancelled_at_second_progress,
                     expect_same, grid, icosphere, info_lines, library_result, rna, set_selection,
                     snapshot, sphere_object)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "python"))
from needle_meshes import needle_sphere  # noqa: E402

pygamer = _pygamer.load()


def test_operators_support_undo_and_redo():
    for cls in (GAMER_OT_coarsen_dense, GAMER_OT_coarsen_flat, GAMER_OT_fill_holes):
        assert cls.bl_options == {'REGISTER', 'UNDO'}
    assert hasattr(bpy.ops.gamer, "coarsen_dense") and hasattr(bpy.ops.gamer, "fill_holes")


def test_coarsen_dense_object_mode_equals_pygamer():
    obj = sphere_object()
    V, F, M, stats = library_result(obj, pygamer.coarsen_dense, rate=1e6, iterations=2)
    assert bpy.ops.gamer.coarsen_dense(rate=1e6, iterations=2) == {'FINISHED'}
    expect_same(obj, V, F, M)
    assert len(obj.data.vertices) == stats["vertices_after"] < stats["vertices_before"]
    assert set(np.unique(M)) == {3, 7}  # markers carried through


def test_coarsen_flat_object_mode_equals_pygamer():
    V, F = grid(10)
    obj = add_object("grid", V, F)
    Vr, Fr, Mr, stats = library_result(obj, pygamer.coarsen_flat, iterations=2)
    assert stats["vertices_after"] < stats["vertices_before"]
    assert bpy.ops.gamer.coarsen_flat(iterations=2) == {'FINISHED'}
    expect_same(obj, Vr, Fr, Mr)


def test_coarsen_property_defaults_equal_pygamer_defaults():
    for cls, options, names in (
            (GAMER_OT_coarsen_dense, pygamer._core.CoarsenDenseOptions(),
             ("rate", "weight", "iterations", "sliver_angle", "keep_volume")),
            (GAMER_OT_coarsen_flat, pygamer._core.CoarsenFlatOptions(),
             ("rate", "weight", "rings", "iterations", "sliver_angle", "keep_volume"))):
        for name in names:
            assert default(cls, name) == pytest.approx(getattr(options, name)), (cls.bl_idname, name)


def needle_object():
    V, F = needle_sphere()
    return add_object("needles", V, F)


# (operator, options, mesh, rate at which the option matters there): keep_volume on a sphere at a
# rate that removes hundreds of vertices (caps cut off), sliver_angle on needles at a rate below
# every criterion (only the sliver rounds remove anything).
ADVANCED = [("coarsen_dense", dict(keep_volume=False), sphere_object, 1e6),
            ("coarsen_flat", dict(keep_volume=False), sphere_object, 1.0),
            ("coarsen_dense", dict(sliver_angle=0.0), needle_object, 1e-9),
            ("coarsen_flat", dict(sliver_angle=0.0), needle_object, 1e-9),
            ("coarsen_dense", dict(sliver_angle=30.0), needle_object, 1e-9)]


@pytest.mark.parametrize("op,kw,make,rate", ADVANCED)
def test_advanced_options_change_the_result_and_equal_the_pygamer_call(op, kw, make, rate):
    obj = make()
    call = getattr(pygamer, op)
    V, F, M, stats = library_result(obj, call, rate=rate, **kw)
    Vd, Fd, Md, _ = library_result(obj, call, rate=rate)   # the same without the option
    assert Fd.shape != F.shape or not np.allclose(Vd, V, atol=1e-5), "the option changed nothing"
    assert getattr(bpy.ops.gamer, op)(rate=rate, **kw) == {'FINISHED'}
    expect_same(obj, V, F, M)


@pytest.mark.parametrize("cls", [GAMER_OT_coarsen_dense, GAMER_OT_coarsen_flat])
def test_redo_panel_shows_the_advanced_options_only_when_asked(cls):
    drawn, _ = drawn_redo_panel(cls, show_advanced=False)
    assert drawn == [*cls.main_options, "show_advanced"]
    assert "sliver_angle" not in drawn and "keep_volume" not in drawn
    drawn, _ = drawn_redo_panel(cls, show_advanced=True)
    assert drawn[-3:] == ["sliver_angle", "keep_volume", "verbose"]
    # Every property of the operator is reachable from its redo panel.
    assert set(drawn) == {p.identifier for p in rna(cls).properties} - {"rna_type"}


def test_coarsen_dense_edit_mode_works_on_the_selection_only():
    obj = sphere_object(markers=False)
    me = obj.data
    co = np.empty(len(me.vertices) * 3, dtype=np.float32)
    me.vertices.foreach_get("co", co)
    sel = co.reshape(-1, 3)[:, 2] > 0
    set_selection(obj, sel)
    V, F, M, stats = library_result(obj, pygamer.coarsen_dense, use_selection=True, rate=1e6)
    bpy.ops.object.mode_set(mode='EDIT')
    assert bpy.ops.gamer.coarsen_dense(rate=1e6) == {'FINISHED'}
    assert obj.mode == 'EDIT'
    bpy.ops.object.mode_set(mode='OBJECT')
    expect_same(obj, V, F, M)
    after = mesh_io.read_mesh(obj)
    # Unselected vertices are all still there, unchanged (as float32 rows).
    kept_low = co.reshape(-1, 3)[~sel]
    assert {tuple(p) for p in kept_low} <= {tuple(p) for p in after.vertices.astype(np.float32)}
    # The surviving selection is selected again.
    assert np.array_equal(after.vertex_selection, sel[stats["vertex_source"]])


def test_select_kept_selects_the_unremovable_vertices():
    obj = sphere_object()
    me = obj.data
    set_selection(obj, np.ones(len(me.vertices), dtype=bool))
    V, F, M, stats = library_result(obj, pygamer.coarsen_dense, use_selection=True, rate=1e6)
    assert "marker_interface" in stats["kept_reasons"].tolist()
    bpy.ops.object.mode_set(mode='EDIT')
    assert bpy.ops.gamer.coarsen_dense(rate=1e6, select_kept=True) == {'FINISHED'}
    bpy.ops.object.mode_set(mode='OBJECT')
    sel = mesh_io.read_mesh(obj).vertex_selection
    assert np.array_equal(np.flatnonzero(sel), np.sort(stats["kept"]))


def test_fill_holes_equals_pygamer_and_closes():
    V, F = icosphere(3)
    keep = V[F].mean(axis=1)[:, 2] < 0.8
    obj = add_object("holed", V, F[keep])
    Vr, Fr, Mr, stats = library_result(obj, pygamer.fill_holes, marker=4)
    assert stats["holes_filled"] == 1
    assert bpy.ops.gamer.fill_holes(marker=4) == {'FINISHED'}
    expect_same(obj, Vr, Fr, Mr)
    a = mesh_io.read_mesh(obj)
    topo = pygamer.SurfaceMesh.from_arrays(a.vertices, a.faces).topology()
    isolated = len(topo["isolated_vertices"])  # the vertices of the removed cap
    assert topo["closed"] and topo["euler_characteristic"] - isolated == 2
    assert (a.markers == 4).sum() == stats["faces_added"]


def test_errors_leave_the_mesh_untouched():
    obj = add_object("empty", np.zeros((3, 3)), [])
    before = snapshot(obj)
    with pytest.raises(RuntimeError, match="Coarse Dense: .*has no faces"):
        bpy.ops.gamer.coarsen_dense()
    assert snapshot(obj) == before
    obj = sphere_object(markers=False)
    set_selection(obj, np.zeros(len(obj.data.vertices), dtype=bool))
    bpy.ops.object.mode_set(mode='EDIT')  # Edit Mode adds its selection attributes once
    bpy.ops.object.mode_set(mode='OBJECT')
    before = snapshot(obj)
    bpy.ops.object.mode_set(mode='EDIT')
    with pytest.raises(RuntimeError, match="no vertex is selected"):
        bpy.ops.gamer.coarsen_flat()
    assert obj.mode == 'EDIT'
    bpy.ops.object.mode_set(mode='OBJECT')
    assert snapshot(obj) == before


def test_coarsen_verbose_reports_every_pass_and_the_kept_vertices_by_reason(capfd):
    obj = sphere_object()
    V, F, M, stats = library_result(obj, pygamer.coarsen_dense, rate=1e6, iterations=2)
    capfd.readouterr()
    assert bpy.ops.gamer.coarsen_dense(rate=1e6, iterations=2) == {'FINISHED'}
    quiet = info_lines(capfd)
    assert len(quiet) == 1 and quiet[0].startswith(
        f"Coarse Dense 'sphere': {stats['vertices_before']} -> {stats['vertices_after']} vertices")
    obj = sphere_object()  # the same input again
    capfd.readouterr()
    assert bpy.ops.gamer.coarsen_dense(rate=1e6, iterations=2, verbose=True) == {'FINISHED'}
    loud = info_lines(capfd)
    assert loud[-1] == quiet[0].replace("'sphere'", f"'{obj.name}'")
    assert loud[:2] == [f"Coarse Dense: pass {i}: {n} vertices removed"
                        for i, n in enumerate(stats["removed_per_pass"], start=1)]
    assert f"Coarse Dense: faces {stats['faces_before']} -> {stats['faces_after']}" in loud
    assert f"Coarse Dense: {stats['sliver_vertices_removed']} vertices of those at slivers (faces with " \
           "an angle below 18 deg)" in loud
    reasons = stats["kept_reasons"]
    assert "marker_interface" in reasons.tolist()
    for reason in set(reasons.tolist()):
        rows = stats["kept"][reasons == reason]
        listed = ", ".join(str(int(r)) for r in rows[:20])
        line = next(x for x in loud if x.startswith(f"Coarse Dense: kept ({reason.replace('_', ' ')}): "))
        assert line.startswith(f"Coarse Dense: kept ({reason.replace('_', ' ')}): {len(rows)} vert")
        assert f"indices {listed}" in line
        assert line.endswith(f"({len(rows) - 20} more)") == (len(rows) > 20)


def test_fill_holes_verbose_reports_every_hole(capfd):
    V, F = icosphere(3)
    centre = V[F].mean(axis=1)[:, 2]
    obj = add_object("holed", V, F[(centre < 0.8) & (centre > -0.8)])  # two caps cut off
    Vr, Fr, Mr, stats = library_result(obj, pygamer.fill_holes)
    assert stats["holes_filled"] == 2
    capfd.readouterr()
    assert bpy.ops.gamer.fill_holes(verbose=True) == {'FINISHED'}
    lines = info_lines(capfd)
    assert lines[:2] == [f"Fill Holes: hole {i} ({len(h['loop'])} boundary vertices): filled, "
                         f"{h['faces_added']} faces and {h['vertices_added']} vertices added"
                         for i, h in enumerate(stats["holes"], start=1)]
    assert lines[2].startswith("Fill Holes 'holed': 2 of 2 holes filled") and len(lines) == 3


@pytest.mark.parametrize("op,kw", [("coarsen_dense", dict(rate=1e6, iterations=3)),
                                   ("coarsen_flat", dict(rate=1.0, iterations=3)),
                                   ("fill_holes", {})])
def test_cancel_from_progress_leaves_the_mesh_untouched(monkeypatch, capfd, op, kw):
    V, F = icosphere(3)
    centre = V[F].mean(axis=1)[:, 2]
    obj = add_object("holed", V, F[(centre < 0.8) & (centre > -0.8)])  # two holes: two reports
    expect_cancelled_at_second_progress(monkeypatch, capfd, obj, op, **kw)
