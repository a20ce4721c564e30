"""gamer.tetrahedralize through Blender with the real TetGen: nested objects moved by object
transforms, volumes, facet markers, the files read back by meshio, equality with the pygamer call,
errors that leave the scene unchanged, and the BlendGAMer 2 t-tubule reference file.

Expected volumes come from the world-coordinate input surfaces (divergence theorem), expected face
markers from the objects' gamer_marker attributes: independent of the code under test."""
import json
import os
import sys

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, batch, mesh_io, tet_ops, tet_props
from helpers import LayoutRecorder, snapshot

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "python"))
from tet_meshes import box, coord_key, icosphere, surface_volume, tet_volumes  # noqa: E402

pygamer = _pygamer.load()


def add(name, d, location=(0, 0, 0), scale=(1, 1, 1), rotation=(0, 0, 0)):
    obj = mesh_io.new_object(name, d["V"], d["F"], d["markers"])
    obj.location, obj.scale, obj.rotation_euler = location, scale, rotation
    return obj


def nested_scene(tmp_path, sphere_hole=False):
    """A box (local [-1,1]^3, scaled 2, rotated, moved to x=5; face marker 10, face 3 unmarked) around
    a sphere (radius 1, moved to x=5.1; face marker 20, faces 0-4 marker 21)."""
    b = box((-1, -1, -1), (1, 1, 1), 10)
    b["markers"][3] = 0
    s = icosphere((0, 0, 0), 1.0, 2, 20)
    s["markers"][:5] = 21
    cube = add("Box", b, location=(5, 0, 0), scale=(2, 2, 2), rotation=(0, 0, 0.3))
    ball = add("Sphere", s, location=(5.1, 0, 0))
    bpy.context.view_layer.update()
    for obj, marker in ((cube, 1), (ball, 2)):
        obj.gamer.domain.is_domain = True
        obj.gamer.domain.region_marker = marker
    ball.gamer.domain.is_hole = sphere_hole
    tet = bpy.context.scene.gamer.tet
    tet.output_dir = str(tmp_path)
    tet.file_name = "cell"
    return cube, ball


def world(obj):
    a = mesh_io.read_mesh(obj, world=True)
    return a.vertices, a.faces, a.markers


def marked_faces(*objs, decimals=None):
    """{sorted corner coordinates: marker} of the marked faces (world coordinates; rounded when
    comparing meshes stored at Blender's float32 precision)."""
    out = {}
    for obj in objs:
        V, F, M = world(obj)
        V = V if decimals is None else np.round(V, decimals)
        out.update({coord_key(V, f): int(m) for f, m in zip(F, M) if m})
    return out


def test_defaults_match_the_issue():
    tet = bpy.context.scene.gamer.tet
    assert tet.max_radius_edge_ratio == pytest.approx(1.3) and tet.min_dihedral_angle == 10.0
    assert tet.keep_input_surface and tet.quality and not tet.second_order
    assert tet.time_limit == 0 and not tet.use_max_volume
    assert not bpy.ops.gamer.tetrahedralize.poll()          # no domains yet


def test_nested_regions_volumes_markers_files(tmp_path):
    meshio = pytest.importorskip("meshio")
    cube, ball = nested_scene(tmp_path)
    tet = bpy.context.scene.gamer.tet
    for prop in ("write_dolfin", "write_xdmf", "write_vtu", "write_gmsh", "write_tetgen",
                 "write_comsol", "write_mcell"):
        setattr(tet, prop, True)
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    res = tet_ops.last_result
    mesh = res["mesh"]
    vol = tet_volumes(mesh.vertices, mesh.cells)
    box_vol = surface_volume(*world(cube)[:2])
    ball_vol = surface_volume(*world(ball)[:2])
    assert box_vol == pytest.approx(64.0, rel=1e-6)          # float32 Blender coordinates
    assert vol.sum() == pytest.approx(box_vol, rel=1e-9)
    assert vol[mesh.cell_markers == 2].sum() == pytest.approx(ball_vol, rel=1e-9)
    assert set(np.unique(mesh.cell_markers)) == {1, 2}
    got = {coord_key(mesh.vertices, f): int(m) for f, m in zip(mesh.faces, mesh.face_markers)}
    assert got == marked_faces(cube, ball)
    assert res["stats"]["unmarked_faces"] == 1

    stem = str(tmp_path / "cell")
    for ext in (".xml", ".xdmf", ".h5", ".vtu", "_faces.vtu", ".msh", ".node", ".ele", ".face",
                ".mphtxt", "_Box.mdl", "_Sphere.mdl"):
        assert os.path.getsize(stem + ext) > 0, ext
    assert sorted(res["files"]) == sorted(tet.result_files.split("; "))
    m = meshio.read(stem + ".vtu")
    assert len(m.points) == mesh.n_vertices and len(m.cells_dict["tetra"]) == mesh.n_cells
    assert np.array_equal(m.cell_data_dict["cell_markers"]["tetra"], mesh.cell_markers)
    f = meshio.read(stem + "_faces.vtu")
    assert {coord_key(f.points, t): int(k) for t, k in
            zip(f.cells_dict["triangle"], f.cell_data_dict["face_markers"]["triangle"])} == got
    g = meshio.read(stem + ".msh")
    assert len(g.cells_dict["tetra"]) == mesh.n_cells
    assert sorted(g.cell_data_dict["gmsh:physical"]["triangle"].tolist()) == \
        sorted(mesh.face_markers.tolist())
    t = meshio.read(stem + ".ele", file_format="tetgen")
    assert len(t.points) == mesh.n_vertices and len(t.cells_dict["tetra"]) == mesh.n_cells
    # meshio reads one XDMF grid only; the HDF5 side of the dolfinx layout (exports.md) with h5py
    h5py = pytest.importorskip("h5py")
    with h5py.File(stem + ".h5", "r") as h5:
        assert h5["Mesh/mesh/geometry"].shape == (mesh.n_vertices, 3)
        assert h5["Mesh/mesh/topology"].shape == (mesh.n_cells, 4)
        assert sorted(h5["MeshTags/cell_tags/Values"][:].tolist()) == sorted(mesh.cell_markers.tolist())
        assert sorted(h5["MeshTags/facet_tags/Values"][:].tolist()) == \
            sorted(mesh.face_markers.tolist())
    mdl = open(stem + "_Sphere.mdl").read()
    assert "Sphere POLYGON_LIST" in mdl and "DEFINE_SURFACE_REGIONS" in mdl

    # Status line and the stored result
    assert not tet.status_error and f"{mesh.n_cells} tets" in tet.status
    assert str(tmp_path) in tet.status and "min dihedral" in tet.status
    assert (tet.result_vertices, tet.result_cells) == (mesh.n_vertices, mesh.n_cells)
    assert tet.result_min_dihedral == pytest.approx(res["quality"]["min_dihedral"], rel=1e-6)
    assert tet.result_min_dihedral > 0


def test_hole_and_loaded_boundary_object(tmp_path):
    cube, ball = nested_scene(tmp_path, sphere_hole=True)
    tet = bpy.context.scene.gamer.tet
    tet.write_dolfin = False
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    mesh = tet_ops.last_result["mesh"]
    vol = tet_volumes(mesh.vertices, mesh.cells)
    expected = surface_volume(*world(cube)[:2]) - surface_volume(*world(ball)[:2])
    assert vol.sum() == pytest.approx(expected, rel=1e-9)
    assert set(np.unique(mesh.cell_markers)) == {1}
    assert tet_ops.last_result["files"] == [] and "files in" not in tet.status
    # The marked boundary faces, as an object with gamer_marker, in its own collection
    coll = bpy.data.collections[tet_ops.RESULT_COLLECTION]
    assert [o.name for o in coll.objects] == ["cell_boundary"]
    obj = coll.objects["cell_boundary"]
    assert marked_faces(obj, decimals=5) == marked_faces(cube, ball, decimals=5)
    assert len(obj.data.polygons) == len(marked_faces(cube, ball))
    # Running again replaces the object instead of adding one
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    assert [o.name for o in coll.objects] == ["cell_boundary"]


def test_operator_equals_pygamer_call_on_the_same_arrays(tmp_path):
    cube, ball = nested_scene(tmp_path)
    tet = bpy.context.scene.gamer.tet
    tet.write_dolfin, tet.load_result = False, False
    tet.max_radius_edge_ratio, tet.min_dihedral_angle, tet.optimization_level = 1.6, 12.0, 3
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    op = tet_ops.last_result
    surfaces = []
    for obj, marker in ((ball, 2), (cube, 1)):       # scene_domains: name order (Box, Sphere)
        V, F, M = world(obj)
        s = pygamer.SurfaceMesh.from_arrays(V, F, M)
        s.domain_marker = marker
        surfaces.append(s)
    mesh, stats = pygamer.tetrahedralize(surfaces[::-1], max_radius_edge_ratio=1.6,
                                         min_dihedral_angle=12.0, optimization_level=3)
    assert "q1.6/12" in stats["switches"] and stats["switches"] == op["stats"]["switches"]
    for key in ("vertices", "cells", "cell_markers", "faces", "face_markers"):
        assert np.array_equal(getattr(mesh, key), getattr(op["mesh"], key)), key


def test_options_are_operator_properties_with_the_panel_settings_as_defaults(tmp_path):
    nested_scene(tmp_path)
    tet = bpy.context.scene.gamer.tet
    tet.write_dolfin, tet.load_result = False, False
    tet.optimization_level = 3                               # from the panel: the script does not give it
    assert bpy.ops.gamer.tetrahedralize(min_dihedral_angle=15, max_radius_edge_ratio=1.8) == {'FINISHED'}
    assert "q1.8/15O3" in tet_ops.last_result["stats"]["switches"]
    assert tet.min_dihedral_angle == 10.0                    # the panel's setting is not changed
    # A property the script gave is not remembered for the next call (SKIP_SAVE): the panel's again.
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    assert "q1.3/10O3" in tet_ops.last_result["stats"]["switches"]


def test_operator_bounds_are_the_cores():
    assert tet_props.BOUNDS == pygamer.TET_OPTION_BOUNDS
    rna = bpy.ops.gamer.tetrahedralize.get_rna_type().properties
    settings = bpy.context.scene.gamer.tet.bl_rna.properties
    for name, (lo, hi) in pygamer.TET_OPTION_BOUNDS.items():
        for props in (rna, settings):
            assert props[name].hard_min == lo, name
            assert props[name].hard_max == (hi if hi is not None else props[name].hard_max), name
            if hi is None:
                assert props[name].hard_max > 1e30, name
    assert rna["min_dihedral_angle"].hard_max == 70.5


def test_size_field_from_the_panel_equals_the_pygamer_call(tmp_path):
    cube, ball = nested_scene(tmp_path)
    tet = bpy.context.scene.gamer.tet
    tet.write_dolfin, tet.load_result = False, False
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    plain = tet_ops.last_result["stats"]
    tet.use_size_field, tet.gradation, tet.use_max_size, tet.max_size = True, 1.4, True, 0.5
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    op = tet_ops.last_result
    assert "m" in op["stats"]["switches"] and "m" not in plain["switches"]
    assert op["stats"]["num_cells"] > plain["num_cells"]     # the cap of 0.5 refines the box
    surfaces = []
    for obj, marker in ((cube, 1), (ball, 2)):
        V, F, M = world(obj)
        s = pygamer.SurfaceMesh.from_arrays(V, F, M)
        s.domain_marker = marker
        surfaces.append(s)
    mesh, _ = pygamer.tetrahedralize(surfaces, size_field={"gradation": 1.4, "max_size": 0.5})
    assert np.array_equal(mesh.cells, op["mesh"].cells)
    # The batch jobs give the size field as operator properties: the same mesh with the panel's field off.
    tet.use_size_field = False
    assert bpy.ops.gamer.tetrahedralize(**batch.size_field_properties(1.4, 0.5)) == {'FINISHED'}
    assert np.array_equal(tet_ops.last_result["mesh"].cells, op["mesh"].cells)
    # A bad size field from a script is the core's ValueError, reported with the scene unchanged.
    with pytest.raises(RuntimeError, match=r"size_field.surface_size must be > 0, got 0"):
        bpy.ops.gamer.tetrahedralize(use_size_field=True, use_surface_size=True, surface_size=0.0)
    assert tet.status_error and "surface_size" in tet.status


def test_missed_bounds_are_reported_as_a_warning(tmp_path):
    # 18 degrees is beyond what TetGen reaches on a sphere in a 12-triangle box (docs/tetrahedralization.md,
    # "Quality bounds"): the run finishes, the status line says which bound was missed and where, and the report is a
    # WARNING; the optimisation setting reaches TetGen as o/<angle>.
    nested_scene(tmp_path)
    tet = bpy.context.scene.gamer.tet
    tet.write_dolfin, tet.load_result = False, False
    tet.min_dihedral_angle, tet.optimization_max_dihedral = 18.0, 140.0
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    bounds = tet_ops.last_result["stats"]["bounds"]
    assert not bounds["met"] and not tet.status_error
    assert "Warning: the mesh misses the asked quality bounds: min dihedral angle" in tet.status
    assert bounds["message"] in tet.status and "o/140" in tet_ops.last_result["stats"]["switches"]


def scene_state():
    objs = {o.name: snapshot(o) if o.type == 'MESH' else None for o in bpy.data.objects}
    return (sorted(objs), sorted(c.name for c in bpy.data.collections),
            sorted(m.name for m in bpy.data.meshes), objs)


def assert_same_state(a, b):
    assert a[:3] == b[:3]
    for name, snap in a[3].items():
        other = b[3][name]
        if snap is None:
            continue
        for x, y in zip(snap, other):
            assert np.array_equal(x, y)


def test_self_intersecting_input_error_names_faces_and_changes_nothing(tmp_path):
    cube, ball = nested_scene(tmp_path)
    me = ball.data
    me.vertices[0].co = -1.5 * me.vertices[0].co            # push a vertex out the other side
    me.update()
    before = scene_state()
    with pytest.raises(RuntimeError, match=r"domain 1 \('Sphere'\) is self-intersecting: "
                                           r"faces \d+ and \d+"):
        bpy.ops.gamer.tetrahedralize()
    assert_same_state(before, scene_state())
    tet = bpy.context.scene.gamer.tet
    assert tet.status_error and "self-intersecting" in tet.status
    assert not os.listdir(tmp_path)                          # no file written
    assert tet_ops.RESULT_COLLECTION not in bpy.data.collections


def test_tetgen_crash_and_time_limit_are_errors_and_blender_lives(tmp_path):
    nested_scene(tmp_path)
    before = scene_state()
    tet = bpy.context.scene.gamer.tet
    try:   # the test hook stays set in this process until it is reset
        pygamer._core._set_tetgen_child_fault("segfault")
        with pytest.raises(RuntimeError, match="TetGen crashed .*signal 11"):
            bpy.ops.gamer.tetrahedralize()
        assert_same_state(before, scene_state())
        tet.time_limit = 0.001
        pygamer._core._set_tetgen_child_fault("hang")
        with pytest.raises(RuntimeError, match="time limit"):
            bpy.ops.gamer.tetrahedralize()
        assert_same_state(before, scene_state())
        assert tet.status_error and "time limit" in tet.status
    finally:
        pygamer._core._set_tetgen_child_fault("none")
    tet.time_limit = 0
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}    # still works afterwards
    assert not tet.status_error


def test_settings_errors_before_tetgen(tmp_path):
    cube, _ = nested_scene(tmp_path)
    tet = bpy.context.scene.gamer.tet
    tet.output_dir = "//"                                    # the .blend file is not saved
    with pytest.raises(RuntimeError, match="not saved yet"):
        bpy.ops.gamer.tetrahedralize()
    tet.output_dir, tet.file_name = str(tmp_path), "a/b"
    with pytest.raises(RuntimeError, match="path separator"):
        bpy.ops.gamer.tetrahedralize()
    tet.file_name = "cell"
    import bmesh
    bm = bmesh.new()
    bm.from_mesh(cube.data)
    bm.faces.ensure_lookup_table()
    bm.faces.remove(bm.faces[0])                            # open the box
    bm.to_mesh(cube.data)
    bm.free()
    with pytest.raises(RuntimeError, match=r"domain 0 \('Box'\) is not closed"):
        bpy.ops.gamer.tetrahedralize()


def test_cancel_through_the_progress_callback_in_a_thread(tmp_path):
    import threading
    nested_scene(tmp_path)
    op_job, _, _ = tet_ops.prepare(bpy.context)
    op_job.cancel = True
    t = threading.Thread(target=op_job.run)
    t.start()
    t.join(30)
    assert isinstance(op_job.error, pygamer.Cancelled)


def test_name_domains():
    names = ["Box", "Sphere"]
    assert tet_ops.name_domains("the surfaces of domains 0 and 1 cross: face 11 of domain 0 "
                                "intersects face 40 of domain 1", names) == \
        "the surfaces of domains 0 ('Box') and 1 ('Sphere') cross: face 11 of domain 0 ('Box') " \
        "intersects face 40 of domain 1 ('Sphere')"


def test_ttubule_reference_file(data_dir, tmp_path):
    ref = os.path.join(data_dir, "reference", "blendgamer",
                       "tt-sr-mit.decimated2k.blendgamer2_marked.blend")
    exp = json.load(open(ref[:-len(".blend")] + ".expected.json"))
    bpy.ops.wm.open_mainfile(filepath=ref)                  # the add-on migrates it on load
    obj = bpy.data.objects[exp["mesh"]["object"]]
    d = obj.gamer.domain
    assert d.is_domain and d.region_marker == 10
    assert d.use_volume_constraint and d.volume_constraint == pytest.approx(5000)
    tet = bpy.context.scene.gamer.tet
    tet.output_dir, tet.file_name, tet.load_result = str(tmp_path), "ttubule", False
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    res = tet_ops.last_result
    mesh = res["mesh"]
    counts = dict(zip(*np.unique(mesh.face_markers, return_counts=True)))
    expected = {int(b["marker"]): int(b["face_count"]) for b in exp["expected"]["boundaries"]}
    assert expected == {30: 666, 40: 666, 50: 467}
    assert {int(k): int(v) for k, v in counts.items()} == expected
    assert res["stats"]["unmarked_faces"] == exp["mesh"]["faces"] - sum(expected.values()) == 199
    assert set(np.unique(mesh.cell_markers)) == {10}
    vol = tet_volumes(mesh.vertices, mesh.cells)
    assert (vol > 0).all()
    # Domain volume: the 4 components are disjoint (not nested); each one's |signed volume|.
    V, F, _ = world(obj)
    n, label = pygamer.SurfaceMesh.from_arrays(V, F).components()
    assert n == 4
    domain_volume = sum(abs(surface_volume(V, F[label == c])) for c in range(n))
    assert vol.sum() == pytest.approx(domain_volume, rel=1e-9)
    assert os.path.getsize(str(tmp_path / "ttubule.xml")) > 0
    # The volume bound reaches TetGen (per-region a) and takes effect. With Y (input surface kept)
    # TetGen cannot split the tets that touch this coarse surface, so some stay above 5000.
    assert "a" in res["stats"]["switches"].split("Y")[1]
    d.use_volume_constraint = False
    assert bpy.ops.gamer.tetrahedralize() == {'FINISHED'}
    unbounded = tet_ops.last_result["mesh"]
    assert mesh.n_cells > unbounded.n_cells
    assert np.count_nonzero(vol > 5000) < np.count_nonzero(
        tet_volumes(unbounded.vertices, unbounded.cells) > 5000)


@pytest.mark.parametrize("error", [False, True])
def test_panel_draws_every_setting_format_and_the_status(tmp_path, error):
    import types
    from blendgamer import panels, tet_props
    nested_scene(tmp_path)
    tet = bpy.context.scene.gamer.tet
    tet.status, tet.status_error = "domain 1 ('Sphere') is self-intersecting: faces 1 and 2", error
    log = []
    panels.GAMER_PT_tetrahedralization.draw(types.SimpleNamespace(layout=LayoutRecorder(log)),
                                            bpy.context)
    props = {c[1][1] for c in log if c[0] == "prop" and c[1][0] == tet}
    assert {p for p, _, _ in tet_props.FORMATS} <= props
    assert {"max_radius_edge_ratio", "min_dihedral_angle", "optimization_level",
            "optimization_max_dihedral", "keep_input_surface", "use_max_volume", "max_volume", "second_order", "time_limit",
            "output_dir", "file_name", "load_result", "export_curvature"} <= props
    assert set(tet_props.OPTION_NAMES) <= props                # the size field's settings too
    assert "gamer.tetrahedralize" in {c[1][0] for c in log if c[0] == "operator"}
    labels = [c for c in log if c[0] == "label"]
    assert any("self-intersecting" in c[2]["text"] for c in labels)
    assert any(c[2].get("icon") == ('ERROR' if error else 'CHECKMARK') for c in labels)
    assert ("set", "alert", error) in log
