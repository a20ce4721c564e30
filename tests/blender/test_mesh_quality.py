"""Mesh Quality additions in headless Blender: each check's findings select exactly the offending
elements, the report is written, curvature lands in a POINT attribute with a colour attribute and
a histogram image; failures leave the mesh unchanged."""
import os

import bmesh
import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, colormap
from helpers import CUBE_F, CUBE_V, add_object, snapshot, two_cubes_sharing_a_vertex

pygamer = _pygamer.load()


def run(check, obj=None):
    if obj is not None:
        bpy.context.view_layer.objects.active = obj
    assert bpy.ops.gamer.quality_check(check=check) == {'FINISHED'}
    return {f.label.split(":")[0]: f for f in bpy.context.active_object.gamer_findings.items}


def select(obj, label):
    items = obj.gamer_findings.items
    index = [i for i, f in enumerate(items) if f.label.split(":")[0] == label][0]
    assert bpy.ops.gamer.select_finding(index=index) == {'FINISHED'}
    assert obj.mode == 'EDIT'
    bm = bmesh.from_edit_mesh(obj.data)
    out = {'VERT': {v.index for v in bm.verts if v.select},
           'EDGE': {e.index for e in bm.edges if e.select},
           'FACE': {f.index for f in bm.faces if f.select}}
    bpy.ops.object.mode_set(mode='OBJECT')
    return out


def fan(n=10, sliver=False):
    t = 2 * np.pi * np.arange(n) / n
    V = np.vstack([[0, 0, 0], np.stack([np.cos(t), np.sin(t), np.zeros(n)], 1)])
    if sliver:
        V[2] = V[1] + 1e-7 * (V[2] - V[1]) / np.linalg.norm(V[2] - V[1])
    F = np.array([[0, 1 + k, 1 + (k + 1) % n] for k in range(n)])
    return V, F


def test_wagon_wheel_selects_exactly_the_hub():
    obj = add_object("fan", *fan(10))
    f = run('WAGON_WHEELS', obj)
    assert f["Valence ≥ 8"].count == 1
    assert select(obj, "Valence ≥ 8")['VERT'] == {0}
    bpy.context.scene.gamer_quality.wagon_wheel_valence = 11
    assert run('WAGON_WHEELS')["Valence ≥ 11"].count == 0


def test_degenerate_edge_and_face():
    obj = add_object("sliver", *fan(10, sliver=True))
    f = run('DEGENERATE', obj)
    assert f["Degenerate faces"].count == 1 and f["Degenerate edges"].count == 1
    assert select(obj, "Degenerate faces")['FACE'] == {0}
    sel = select(obj, "Degenerate edges")
    edge = obj.data.edges[next(iter(sel['EDGE']))]
    assert set(edge.vertices) == {1, 2} and len(sel['EDGE']) == 1


def test_angles_on_a_cube_select_its_triangles():
    obj = add_object("cube", CUBE_V, CUBE_F)
    s = bpy.context.scene.gamer_quality
    s.min_angle = 46.0      # every triangle of the cube is 45-45-90
    f = run('ANGLES', obj)
    assert f["Angle < 46°"].count == 12 and f["Angle > 150°"].count == 0
    assert select(obj, "Angle < 46°")['FACE'] == set(range(12))
    s.min_angle = 15.0
    assert run('ANGLES')["Angle < 15°"].count == 0


def test_self_intersections_of_two_overlapping_cubes():
    V = np.concatenate([CUBE_V, CUBE_V + [0.5, 0.5, 0.5]])
    F = np.concatenate([CUBE_F, CUBE_F + 8])
    obj = add_object("cubes", V, F)
    f = run('INTERSECTIONS', obj)
    pairs = pygamer.self_intersections(pygamer.SurfaceMesh.from_arrays(V, F))
    want = set(np.unique(pairs).tolist())
    assert f["Self-intersecting faces"].count == len(want) > 0
    # Both cubes take part, and the operator's list equals the library call on the same arrays.
    assert any(i < 12 for i in want) and any(i >= 12 for i in want)
    assert select(obj, "Self-intersecting faces")['FACE'] == want


def test_solid_check_finds_the_bow_tie_vertex():
    V, F = two_cubes_sharing_a_vertex()
    obj = add_object("bowtie", V, F)
    f = run('SOLID', obj)
    assert f["Non-manifold vertices"].count == 1 and f["Boundary edges"].count == 0
    assert select(obj, "Non-manifold vertices")['VERT'] == {6}


def test_all_checks_replace_only_their_findings():
    obj = add_object("fan", *fan(10))
    run('ALL', obj)
    n = len(obj.gamer_findings.items)
    assert n == 2 + 1 + 2 + 1 + 5   # angles, wagon wheels, degenerate, intersections, solid
    run('WAGON_WHEELS')
    assert len(obj.gamer_findings.items) == n


def test_beetle_nonmanifold_edges_are_selected(data_dir):
    bpy.ops.wm.obj_import(filepath=os.path.join(data_dir, "test_meshes", "classic", "beetle.obj"))
    obj = bpy.context.selected_objects[0]
    f = run('SOLID', obj)
    assert f["Non-manifold edges"].count == 47
    sel = select(obj, "Non-manifold edges")
    assert len(sel['EDGE']) == 47
    # Independent check with bmesh: exactly the edges with three or more faces.
    bpy.ops.object.mode_set(mode='EDIT')
    bm = bmesh.from_edit_mesh(obj.data)
    assert {e.index for e in bm.edges if len(e.link_faces) > 2} == sel['EDGE']
    bpy.ops.object.mode_set(mode='OBJECT')


def test_curvature_attribute_colours_and_histogram(tmp_path):
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=4, radius=2.0)
    obj = bpy.context.active_object
    s = bpy.context.scene.gamer_quality
    s.histogram_path = str(tmp_path / "hist.png")
    assert bpy.ops.gamer.curvature() == {'FINISHED'}
    attr = obj.data.attributes["gamer_mdsb_mean"]
    assert attr.domain == 'POINT' and attr.data_type == 'FLOAT'
    vals = np.empty(len(obj.data.vertices), dtype=np.float32)
    attr.data.foreach_get("value", vals)
    assert np.allclose(vals, 0.5, rtol=0.03)          # H = 1/r
    col = obj.data.color_attributes["gamer_curvature_color"]
    assert col.domain == 'POINT' and col.data_type == 'FLOAT_COLOR'
    rgba = np.empty(len(obj.data.vertices) * 4, dtype=np.float32)
    col.data.foreach_get("color", rgba)
    assert np.allclose(rgba.reshape(-1, 4), colormap.colors(vals, *colormap.value_range(
        vals, signed=True), signed=True), atol=1e-3)
    assert "GAMer Curvature Histogram" in bpy.data.images
    assert (tmp_path / "hist.png").read_bytes()[:4] == b"\x89PNG"
    # Jets, an unsigned quantity and a fixed range: viridis ends.
    s.curvature_method, s.curvature_quantity, s.range_mode = 'jet', 'deviatoric', 'FIXED'
    s.fixed_min, s.fixed_max = 0.0, 1.0
    assert bpy.ops.gamer.curvature() == {'FINISHED'}
    assert "gamer_jet_deviatoric" in obj.data.attributes


def test_colormap_is_centred_for_signed_values():
    lo, hi = colormap.value_range(np.array([-1.0, 0.0, 3.0]), "PERCENTILE", 0, 100, signed=True)
    assert (lo, hi) == (-3.0, 3.0)
    c = colormap.colors(np.array([0.0]), lo, hi, signed=True)
    assert np.allclose(c[0, :3], 0.968627, atol=1e-5)   # white at 0
    with pytest.raises(ValueError, match="max > min"):
        colormap.value_range([1.0], "FIXED", fixed=(1.0, 1.0))


def test_mesh_report_written(tmp_path):
    obj = add_object("cube", CUBE_V, CUBE_F)
    bpy.context.scene.gamer_quality.report_path = str(tmp_path / "cube")
    assert bpy.ops.gamer.mesh_report() == {'FINISHED'}
    import json
    r = json.load(open(tmp_path / "cube.json"))
    assert r["geometry"]["volume"] == pytest.approx(1.0) and r["topology"]["genus"] == 0
    for name in ("cube.txt", "cube_angles.png", "cube_valence.png", "cube_curvature.png"):
        assert (tmp_path / name).exists()


def test_no_faces_fails_and_leaves_mesh_unchanged():
    obj = add_object("points", np.eye(3), np.zeros((0, 3), dtype=int))
    before = snapshot(obj)
    with pytest.raises(RuntimeError, match="no faces"):
        bpy.ops.gamer.quality_check(check='ALL')
    with pytest.raises(RuntimeError, match="no faces"):
        bpy.ops.gamer.curvature()
    after = snapshot(obj)
    for a, b in zip(before, after):
        assert np.array_equal(a, b)
