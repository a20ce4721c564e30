"""gamer.smooth_surface / normal_smooth / refine give the same result as the pygamer calls, in
Object Mode (whole mesh) and Edit Mode (selection), carry markers, keep pygamer's defaults, and
leave the mesh exactly as it was on failure or cancellation."""
import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, mesh_io
from blendgamer.smooth_ops import GAMER_OT_normal_smooth, GAMER_OT_refine, GAMER_OT_smooth_surface
from helpers import (add_object, default, drawn_redo_panel, expect_cancelled_at_second_progress,
                     expect_same, info_lines, library_result, rna, set_selection, signed_volume,
                     snapshot, sphere_object)

pygamer = _pygamer.load()
OPERATORS = (GAMER_OT_smooth_surface, GAMER_OT_normal_smooth, GAMER_OT_refine)


def noisy_sphere(level=3, markers=True, seed=1):
    obj = sphere_object(level, markers=markers)
    a = mesh_io.read_mesh(obj)
    rng = np.random.default_rng(seed)
    V = a.vertices * (1 + 0.05 * rng.standard_normal((len(a.vertices), 1)))
    mesh_io.write_mesh(obj, V, a.faces, a.markers)
    return obj


def test_operators_support_undo_redo_and_have_documented_properties():
    for cls in OPERATORS:
        assert cls.bl_options == {'REGISTER', 'UNDO'}
        for p in rna(cls).properties:
            if p.identifier not in ("rna_type", "show_advanced"):
                assert p.name and p.description, (cls.bl_idname, p.identifier)
    assert all(hasattr(bpy.ops.gamer, n) for n in ("smooth_surface", "normal_smooth", "refine"))


def test_property_defaults_equal_pygamer_defaults():
    s, n = pygamer.SmoothOptions(), pygamer.NormalSmoothOptions()
    for name in ("iterations", "rings", "preserve_ridges", "flip_edges", "keep_volume"):
        assert default(GAMER_OT_smooth_surface, name) == getattr(s, name), name
    assert default(GAMER_OT_smooth_surface, "ridge_angle") == pytest.approx(s.ridge_angle)
    assert default(GAMER_OT_normal_smooth, "anisotropy") == pytest.approx(n.anisotropy)
    assert default(GAMER_OT_normal_smooth, "iterations") == n.iterations


def test_smooth_object_mode_equals_pygamer_and_keeps_markers():
    obj = noisy_sphere()
    kw = dict(iterations=3, preserve_ridges=True, ridge_angle=50.0, rings=3, flip_edges=True)
    V, F, M, stats = library_result(obj, pygamer.smooth_surface, **kw)
    assert stats["vertices_moved"] > 0 and stats["flips"] > 0
    assert bpy.ops.gamer.smooth_surface(**kw) == {'FINISHED'}
    expect_same(obj, V, F, M)
    assert set(np.unique(M)) == {3, 7}


def test_smooth_keep_volume_off_changes_the_result_and_equals_pygamer():
    obj = noisy_sphere()
    V, F, M, _ = library_result(obj, pygamer.smooth_surface, iterations=3, keep_volume=False)
    Vd, _, _, _ = library_result(obj, pygamer.smooth_surface, iterations=3)
    assert not np.allclose(V, Vd, atol=1e-5)
    assert bpy.ops.gamer.smooth_surface(iterations=3, keep_volume=False) == {'FINISHED'}
    expect_same(obj, V, F, M)


def test_smooth_fix_orientation_first_equals_orient_then_smooth():
    obj = noisy_sphere(markers=False)
    a = mesh_io.read_mesh(obj)
    F = a.faces.copy()
    F[:40] = F[:40, ::-1]  # 40 faces wound the wrong way
    mesh_io.write_mesh(obj, a.vertices, F, a.markers)
    a = mesh_io.read_mesh(obj)
    mesh = pygamer.SurfaceMesh.from_arrays(a.vertices, a.faces, a.markers)
    assert pygamer.orient_outward(mesh)["faces_flipped"] > 0
    assert signed_volume(mesh.vertices, mesh.faces) > 0  # consistent and outward
    pygamer.smooth_surface(mesh, iterations=2)
    assert bpy.ops.gamer.smooth_surface(iterations=2, fix_orientation=True) == {'FINISHED'}
    expect_same(obj, mesh.vertices, mesh.faces, mesh.markers)


def test_normal_smooth_object_mode_equals_pygamer():
    obj = noisy_sphere()
    V, F, M, stats = library_result(obj, pygamer.normal_smooth, anisotropy=2.5, iterations=2)
    assert stats["vertices_moved"] > 0
    assert bpy.ops.gamer.normal_smooth(anisotropy=2.5, iterations=2) == {'FINISHED'}
    expect_same(obj, V, F, M)


def test_refine_object_mode_equals_pygamer_twice_and_keeps_markers():
    obj = sphere_object(2)
    a = mesh_io.read_mesh(obj)
    mesh = pygamer.SurfaceMesh.from_arrays(a.vertices, a.faces, a.markers)
    pygamer.refine(mesh)
    pygamer.refine(mesh)
    assert bpy.ops.gamer.refine(iterations=2) == {'FINISHED'}
    expect_same(obj, mesh.vertices, mesh.faces, mesh.markers)
    assert len(obj.data.polygons) == 16 * len(a.faces)  # 1 -> 4, twice
    # Every child keeps its parent's marker: the marker counts scale by 16.
    assert np.array_equal(np.bincount(mesh.markers), 16 * np.bincount(a.markers))


@pytest.mark.parametrize("op,call,kw", [
    ("smooth_surface", pygamer.smooth_surface, dict(iterations=3)),
    ("normal_smooth", pygamer.normal_smooth, dict(anisotropy=1.0)),
])
def test_edit_mode_moves_only_the_selected_vertices(op, call, kw):
    obj = noisy_sphere()
    before = mesh_io.read_mesh(obj)
    sel = before.vertices[:, 2] > 0
    set_selection(obj, sel)
    V, F, M, stats = library_result(obj, call, use_selection=True, **kw)
    bpy.ops.object.mode_set(mode='EDIT')
    assert getattr(bpy.ops.gamer, op)(**kw) == {'FINISHED'}
    assert obj.mode == 'EDIT'
    bpy.ops.object.mode_set(mode='OBJECT')
    expect_same(obj, V, F, M)
    after = mesh_io.read_mesh(obj)
    moved = np.any(after.vertices.astype(np.float32) != before.vertices.astype(np.float32), axis=1)
    assert moved.any() and not moved[~sel].any()  # unselected rows bit for bit the same
    assert np.array_equal(after.markers, before.markers)


def test_refine_edit_mode_splits_the_selection_and_selects_the_result():
    obj = sphere_object(2)
    before = mesh_io.read_mesh(obj)
    sel = before.vertices[:, 2] > 0.3
    set_selection(obj, sel)
    V, F, M, stats = library_result(obj, pygamer.refine, use_selection=True)
    assert 0 < stats["faces_split"] < len(before.faces)
    bpy.ops.object.mode_set(mode='EDIT')
    assert bpy.ops.gamer.refine() == {'FINISHED'}
    bpy.ops.object.mode_set(mode='OBJECT')
    expect_same(obj, V, F, M)
    after = mesh_io.read_mesh(obj)
    assert np.array_equal(after.vertices[:len(sel)].astype(np.float32), before.vertices.astype(np.float32))
    assert np.array_equal(after.vertex_selection[:len(sel)], sel)
    assert after.vertex_selection[len(sel):].all()


def test_errors_leave_the_mesh_untouched():
    obj = add_object("empty", np.zeros((3, 3)), [])
    before = snapshot(obj)
    for op, label in (("smooth_surface", "Smooth"), ("normal_smooth", "Normal Smooth"), ("refine", "Refine")):
        with pytest.raises(RuntimeError, match=f"{label}: .*has no faces"):
            getattr(bpy.ops.gamer, op)()
        assert snapshot(obj) == before
    obj = sphere_object(markers=False)
    set_selection(obj, np.zeros(len(obj.data.vertices), dtype=bool))
    bpy.ops.object.mode_set(mode='EDIT')  # Edit Mode adds its selection attributes once
    bpy.ops.object.mode_set(mode='OBJECT')
    before = snapshot(obj)
    bpy.ops.object.mode_set(mode='EDIT')
    with pytest.raises(RuntimeError, match="no vertex is selected"):
        bpy.ops.gamer.smooth_surface()
    bpy.ops.object.mode_set(mode='OBJECT')
    assert snapshot(obj) == before


@pytest.mark.parametrize("op,kw", [("smooth_surface", dict(iterations=5)),
                                   ("normal_smooth", dict(iterations=5)),
                                   ("refine", dict(iterations=3))])
def test_cancel_from_progress_leaves_the_mesh_untouched(monkeypatch, capfd, op, kw):
    expect_cancelled_at_second_progress(monkeypatch, capfd, noisy_sphere(), op, **kw)


def test_smooth_reports_one_line_and_with_verbose_every_iteration(capfd):
    obj = noisy_sphere()
    V, F, M, stats = library_result(obj, pygamer.smooth_surface, iterations=3)
    assert stats["flips"] > 0
    capfd.readouterr()
    assert bpy.ops.gamer.smooth_surface(iterations=3) == {'FINISHED'}
    quiet = info_lines(capfd)
    n = len(V)
    assert quiet == [f"Smooth 'sphere': {n} -> {n} vertices ({stats['vertices_moved']} moved, "
                     f"{stats['flips']} edge flips), min angle {stats['min_angle_before']:.1f} -> "
                     f"{stats['min_angle_after']:.1f} deg"]
    obj = noisy_sphere()  # a second copy of the same input (same seed), now the active object
    capfd.readouterr()
    assert bpy.ops.gamer.smooth_surface(iterations=3, verbose=True) == {'FINISHED'}
    loud = info_lines(capfd)
    assert loud[-1] == quiet[0].replace("'sphere'", f"'{obj.name}'")  # the summary comes last
    flips = [f"Smooth: iteration {i}: {k} edge flip{'s' if k != 1 else ''}"
             for i, k in enumerate(stats["flips_per_iteration"], start=1)]
    assert loud[:3] == flips and len(flips) == 3
    assert f"Smooth: {stats['vertices_moved']} vertices moved, largest single step " \
           f"{stats['max_displacement']:.4g}" in loud
    assert f"Smooth: {stats['free_vertices']} free, {stats['fixed_vertices']} fixed vertices " \
           f"(boundary, non-manifold, unselected or ridge; {stats['ridge_vertices']} on ridges)" in loud
    assert any(line.startswith("Smooth: angles: min ") for line in loud)


def test_refine_and_normal_smooth_verbose_details(capfd):
    obj = sphere_object(2)
    faces = len(obj.data.polygons)
    capfd.readouterr()
    assert bpy.ops.gamer.refine(iterations=2, verbose=True) == {'FINISHED'}
    lines = info_lines(capfd)
    # 1 -> 4 per round; an icosphere (closed, genus 0) then has F/2 + 2 vertices.
    assert lines[:2] == [f"Refine: round 1: {4 * faces // 2 + 2} vertices, {4 * faces} faces",
                         f"Refine: round 2: {16 * faces // 2 + 2} vertices, {16 * faces} faces"]
    assert lines[2].startswith("Refine 'sphere': ") and len(lines) == 3
    obj = noisy_sphere()
    V, F, M, stats = library_result(obj, pygamer.normal_smooth, iterations=2)
    capfd.readouterr()
    assert bpy.ops.gamer.normal_smooth(iterations=2, verbose=True) == {'FINISHED'}
    lines = info_lines(capfd)
    assert f"Normal Smooth: {stats['free_vertices']} free vertices, 2 passes" in lines
    assert lines[-1].startswith("Normal Smooth '") and len(lines) == 4


def test_smooth_redo_panel_shows_verbose_with_the_advanced_options():
    drawn, log = drawn_redo_panel(GAMER_OT_smooth_surface, show_advanced=False)
    assert drawn == ["iterations", "preserve_ridges", "ridge_angle", "flip_edges", "show_advanced"]
    assert ("set", "enabled", False) in log      # Ridge Angle greyed out: Preserve Ridges is off
    drawn, _ = drawn_redo_panel(GAMER_OT_smooth_surface, show_advanced=True)
    assert drawn[5:] == ["rings", "keep_volume", "fix_orientation", "verbose"]
    assert set(drawn) == {p.identifier for p in rna(GAMER_OT_smooth_surface).properties} - {"rna_type"}
