"""Migration of files written by the original BlendGAMer 2 (2.0.x), checked against the ground truth
in shared/data/reference/blendgamer/*.expected.json (read by a Blender without any add-on), plus
synthetic legacy layouts for the cases those files do not have."""
import glob
import hashlib
import json
import os

import bpy
import numpy as np
import pytest

from blendgamer import metadata, migrate_blendgamer2, mesh_io
from helpers import CUBE_F, CUBE_V, add_object

REF = "reference/blendgamer"


def ref_files(data_dir):
    files = sorted(glob.glob(os.path.join(data_dir, REF, "*.expected.json")))
    if not files:
        pytest.skip("no BlendGAMer 2 reference files")
    return files


def faces_sha1(idx):
    return hashlib.sha1(",".join(str(int(i)) for i in sorted(idx)).encode()).hexdigest()


def array_sha1(coll, attr, n, dtype, width=1):
    buf = np.empty(n * width, dtype=dtype)
    coll.foreach_get(attr, buf)
    return hashlib.sha1(buf.astype("<" + np.dtype(dtype).str[1:]).tobytes()).hexdigest()


def rna_default(exp, type_name, key):
    return exp["rna_schema_blendgamer_2_0_8"]["types"][type_name][key]["default"]


def raw_value(path):
    """Evaluates a path like bpy.data.scenes['Scene']['gamer']['x'] from the JSON 'raw' section."""
    return eval(path, {"bpy": bpy})   # noqa: S307  (paths come from the committed ground truth)


@pytest.fixture(scope="module")
def expected_files(request):
    from conftest import DATA_DIR
    if not os.path.isdir(DATA_DIR):
        pytest.skip("shared test data not found")
    return ref_files(DATA_DIR)


def open_reference(json_path):
    with open(json_path) as f:
        exp = json.load(f)
    blend = json_path.replace(".expected.json", ".blend")
    bpy.ops.wm.open_mainfile(filepath=blend)
    obj = bpy.data.objects[exp["mesh"]["object"]]
    if obj.mode != 'OBJECT':
        bpy.context.view_layer.objects.active = obj
        bpy.ops.object.mode_set(mode='OBJECT')
    return exp, obj


def test_reference_files_migrate_with_every_boundary_face_domain_and_setting(expected_files):
    for path in expected_files:
        exp, obj = open_reference(path)
        e = exp["expected"]
        scene = bpy.context.scene
        assert scene.gamer.schema_version == metadata.SCHEMA_VERSION
        assert obj.gamer.schema_version == metadata.SCHEMA_VERSION
        # Boundaries: name, marker value, colour, in list order.
        bnds = obj.gamer.boundaries
        want = sorted(e["boundaries"], key=lambda b: b["boundary_list_position"])
        assert [(b.name, b.marker) for b in bnds] == [(w["name"], w["marker"]) for w in want]
        for b, w in zip(bnds, want):
            assert tuple(b.color) == pytest.approx(w["color_rgba"], abs=1e-7)
        act = e["active_bnd_index"]
        assert bnds[obj.gamer.active_boundary_index].marker == want[act]["marker"]
        # Faces: gamer_marker holds the marker VALUE; same face sets as the boundary ids.
        mk = mesh_io.read_markers(obj.data)
        assert len(mk) == exp["mesh"]["faces"]
        for w in want:
            idx = np.flatnonzero(mk == w["marker"])
            assert len(idx) == w["face_count"], w["name"]
            assert faces_sha1(idx) == w["faces_sha1"], w["name"]
            assert idx[:10].tolist() == w["first_faces"]
        un = np.flatnonzero(mk == 0)
        assert len(un) == e["unmarked_faces"]["face_count"]
        assert faces_sha1(un) == e["unmarked_faces"]["faces_sha1"]
        # Domain.
        (dom_exp,) = e["tet_domains"]
        dobj = bpy.data.objects[dom_exp["object_pointer"]]
        d = dobj.gamer.domain
        assert d.is_domain
        assert d.is_hole is bool(dom_exp["is_hole"]["value"])
        assert d.region_marker == dom_exp["marker"]["value"]
        assert d.use_volume_constraint is bool(dom_exp["constrain_vol"]["value"])
        assert d.volume_constraint == pytest.approx(dom_exp["vol_constraint"]["value"])
        assert d.region_point is None and dom_exp["region_point"]["value"] is None
        # Tet settings (effective values, absent keys = RNA defaults).
        imp = scene.gamer.blendgamer2
        assert imp.imported and imp.source_version == e["stored_version_string"]
        for key, spec in e["tet_settings"].items():
            name = migrate_blendgamer2.setting_name("tet", key)
            if not hasattr(imp, name):
                assert key in ("active_domain_index", "next_id", "show_settings", "status")
                continue
            got = getattr(imp, name)
            if isinstance(got, float):
                assert got == pytest.approx(spec["value"], rel=1e-6), key
            else:
                assert got == (bool(spec["value"]) if isinstance(got, bool) else spec["value"])
        # ... and they reach this add-on's own settings where it has an equivalent.
        tet_value = {key: spec["value"] for key, spec in e["tet_settings"].items()}
        assert scene.gamer.tet.min_dihedral_angle == pytest.approx(tet_value["min_dihedral"], rel=1e-6)
        assert scene.gamer.tet.max_radius_edge_ratio == pytest.approx(tet_value["max_aspect_ratio"], rel=1e-6)
        assert scene.gamer.tet.write_dolfin is bool(tet_value["dolfin"])
        assert scene.gamer.tet.file_name == tet_value["export_filebase"]
        assert scene.gamer_quality.min_angle == imp.quality_min_angle
        assert scene.gamer_quality.wagon_wheel_valence == imp.quality_n_wagon_edges
        # Conditioning and quality settings that changed, and the defaults of the others.
        groups = {"surfmesh_improvement_properties": ("conditioning",
                                                      "SurfaceMeshImprovementProperties"),
                  "mesh_quality_properties": ("quality", "MeshQualityReportProperties")}
        changed = {}
        for c in e["scene_gamer_changes_vs_input"]:
            for grp, (prefix, _) in groups.items():
                tail = f"['{grp}']['"
                if tail in c["path"]:
                    changed[(prefix, c["path"].split(tail)[1].rstrip("']"))] = c["fixture"]
        assert len(changed) == 12
        assert imp.conditioning_source == "surfmesh_improvement_properties"
        for prefix, key, kind, _ in migrate_blendgamer2.SETTINGS:
            if prefix == "tet":
                continue
            type_name = [t for p, t in groups.values() if p == prefix][0]
            want_v = changed.get((prefix, key), rna_default(exp, type_name, key))
            got = getattr(imp, migrate_blendgamer2.setting_name(prefix, key))
            if kind == 'FLOAT':
                assert got == pytest.approx(want_v, rel=1e-6), key
            elif kind == 'BOOL':
                assert got is bool(want_v), key
            else:
                assert got == want_v, key
        # The original data is left readable and unchanged.
        for p, typ, value in exp["raw"]["fixture"]["scene"]:
            got = raw_value(p)
            if value is None:
                continue
            if isinstance(value, float):
                assert got == pytest.approx(value, rel=1e-7), p
            elif typ.startswith("ID pointer"):
                assert got.name == value, p
            else:
                assert got == value, p
        for name, rows in exp["raw"]["fixture"]["objects"].items():
            for p, typ, value in rows:
                got = raw_value(p)
                if value is not None:
                    assert got == value, p
        for name, m in exp["raw"]["fixture"]["materials"].items():
            mat = bpy.data.materials[name]
            assert tuple(mat.diffuse_color) == pytest.approx(m["diffuse_color"], abs=1e-7)
        me = obj.data
        assert [s.material.name for s in obj.material_slots] == exp["mesh"]["mesh_materials"]
        assert array_sha1(me.attributes["marker"].data, "value", len(me.polygons), np.int32) == \
            exp["mesh"]["sha1_marker_attribute_int32_le"]
        assert array_sha1(me.polygons, "material_index", len(me.polygons), np.int32) == \
            exp["mesh"]["sha1_material_index_int32_le"]
        assert array_sha1(me.vertices, "co", len(me.vertices), np.float32, 3) == \
            exp["mesh"]["sha1_vertex_co_float32_le"]
        assert array_sha1(me.loops, "vertex_index", len(me.loops), np.int32) == \
            exp["mesh"]["sha1_face_vertex_indices_int32_le"]
        # Logged.
        log = scene.gamer.migration_log
        assert "BlendGAMer (2, 0, 8)" in log and "3 boundaries migrated" in log
        assert f"{len(mk) - len(un)} of {len(mk)} faces marked" in log


def test_reference_migration_run_again_changes_nothing(expected_files):
    exp, obj = open_reference(expected_files[-1])
    before = ([(b.name, b.marker, tuple(b.color)) for b in obj.gamer.boundaries],
              mesh_io.read_markers(obj.data).tolist())
    assert metadata.migrate_file() == []                     # already schema 1
    log = []
    migrate_blendgamer2.migrate_object(obj, log)             # forced: same result
    migrate_blendgamer2.migrate_scene(bpy.context.scene, log)
    after = ([(b.name, b.marker, tuple(b.color)) for b in obj.gamer.boundaries],
             mesh_io.read_markers(obj.data).tolist())
    assert after == before


def test_blendgamer_2_0_3_tutorial_file_saved_in_edit_mode(data_dir):
    path = os.path.join(data_dir, "cell_meshes", "cru_ttubule", "tt-sr-mit.gamer_proc_1.blend")
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    imp = scene.gamer.blendgamer2
    assert imp.imported and imp.source_version == "(2, 0, 3)"
    # Its conditioning settings sit in the pre-rename group (README: dense_rate 1.0,
    # dense_iter 5, smooth_iter 20); quality n_wagon_edges 9, min_angle 15.
    assert imp.conditioning_source == "surfmesh_procs"
    assert (imp.conditioning_dense_rate, imp.conditioning_dense_iter,
            imp.conditioning_smooth_iter) == (1.0, 5, 20)
    assert (imp.quality_n_wagon_edges, imp.quality_min_angle) == (9, 15)
    assert imp.tet_min_dihedral == 10.0                      # absent: RNA default
    assert scene.gamer.schema_version == 1
    obj = bpy.data.objects["obj1_T-Tub_1"]
    assert obj.mode == 'EDIT'                                # left as the user saved it
    assert len(obj.gamer.boundaries) == 0
    assert scene["gamer"]["gamer_version"] == "(2, 0, 3)"    # original untouched
    assert dict(scene["gamer"]["surfmesh_procs"]) == {"dense_rate": 1.0, "dense_iter": 5,
                                                      "smooth_iter": 20}


# ---- synthetic legacy layouts (cases the reference files do not cover) ------------------------

def save_legacy(tmp_path, name="legacy.blend", edit=None):
    """Saves the current data as a BlendGAMer 2 file: no schema stamps."""
    for block in list(bpy.data.scenes) + list(bpy.data.objects):
        if "schema_version" in block.gamer.keys():
            del block.gamer["schema_version"]
    if edit is not None:
        bpy.context.view_layer.objects.active = edit
        bpy.ops.object.mode_set(mode='EDIT')
    handlers = bpy.app.handlers.save_pre
    handlers.remove(metadata.on_save_pre)
    try:
        bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / name))
    finally:
        handlers.append(metadata.on_save_pre)
    if edit is not None:
        bpy.ops.object.mode_set(mode='OBJECT')
    return str(tmp_path / name)


def legacy_write(id_block, key, value):
    """Stores what BlendGAMer 2 left in id_block['gamer'][key]: ID properties, where every
    Blender finds an old file's data. (Through `id_block.gamer[key]` it would land, from Blender
    5.0 on, in the separate storage of the add-on's own registered properties instead.)"""
    if id_block.get("gamer") is None:
        id_block["gamer"] = {}
    id_block["gamer"][key] = value


def legacy_cube(ids, boundaries, version="(2, 0, 5)", colors=None):
    obj = add_object("cell", CUBE_V, CUBE_F)
    attr = obj.data.attributes.new("marker", 'INT', 'FACE')
    attr.data.foreach_set("value", np.asarray(ids, dtype=np.int32))
    scene = bpy.context.scene
    legacy_write(scene, "gamer_version", version)
    legacy_write(scene, "boundary_id_counter", max([b.get("boundary_id", 0) for b in boundaries] + [0]))
    legacy_write(obj, "markers", {"boundary_list": boundaries, "active_bnd_index": 0})
    for bid, rgba in (colors or {}).items():
        mat = bpy.data.materials.new(f"{bid}_mat")
        mat["gamer"] = {"boundary_id": bid}
        mat.diffuse_color = rgba
        mat.use_fake_user = True             # as BlendGAMer 2 does (else not saved)
    return obj


def test_absent_keys_zero_and_duplicate_markers_orphans_and_missing_materials(tmp_path):
    ids = [1, 1, 2, 2, 3, 3, 4, 4, 9, 9, 0, 0]
    legacy_cube(ids, [
        {"name": "1", "boundary_id": 1, "boundary_name": "a"},               # marker absent -> 1
        {"name": "2", "boundary_id": 2, "boundary_name": "b", "marker": 0},  # 0 is unmarked here
        {"name": "3", "boundary_id": 3, "boundary_name": "c", "marker": 1},  # same as 'a'
        {"name": "4", "boundary_id": 4, "marker": 8}],                       # name absent
        colors={1: (1, 0, 0, 1), 2: (0, 1, 0, 1), 4: (0, 0, 1, 1)})
    path = save_legacy(tmp_path)
    bpy.ops.wm.open_mainfile(filepath=path)
    obj = bpy.data.objects["cell"]
    got = [(b.name, b.marker) for b in obj.gamer.boundaries]
    assert got == [("a", 1), ("b", 2), ("Boundary", 8)]
    assert mesh_io.read_markers(obj.data).tolist() == [1, 1, 2, 2, 1, 1, 8, 8, 0, 0, 0, 0]
    log = bpy.context.scene.gamer.migration_log
    assert "'b' had marker 0" in log and "it gets marker 2" in log
    assert "share marker 1; merged" in log
    assert "2 faces carry boundary ids [9] that no boundary has" in log
    assert tuple(obj.gamer.boundaries[0].color) == pytest.approx((1, 0, 0, 1))
    assert obj.data.attributes["marker"].data[8].value == 9              # original kept


def test_pre_2_0_7_domain_by_name_hole_region_point_and_missing_object(tmp_path):
    add_object("outer", CUBE_V, CUBE_F)
    add_object("inner", CUBE_V * 0.5, CUBE_F)
    seed = bpy.data.objects.new("seed", None)
    bpy.context.scene.collection.objects.link(seed)
    scene = bpy.context.scene
    legacy_write(scene, "gamer_version", "(2, 0, 6)")
    legacy_write(scene, "tet_group", {"domain_list": [
        {"name": "1", "domain_id": 1, "object_name": "outer", "marker": 3, "region_point": seed},
        {"name": "2", "domain_id": 2, "object_name": "inner", "is_hole": 1},
        {"name": "3", "domain_id": 3, "object_name": "gone"}],
        "min_dihedral": 15.0})
    path = save_legacy(tmp_path)
    bpy.ops.wm.open_mainfile(filepath=path)
    outer, inner = bpy.data.objects["outer"].gamer.domain, bpy.data.objects["inner"].gamer.domain
    assert (outer.is_domain, outer.is_hole, outer.region_marker) == (True, False, 3)
    assert outer.region_point.name == "seed"
    assert not outer.use_volume_constraint and outer.volume_constraint == 10.0   # defaults
    assert (inner.is_domain, inner.is_hole, inner.region_marker) == (True, True, -1)
    s = bpy.context.scene.gamer
    assert s.blendgamer2.tet_min_dihedral == 15.0
    assert "its object is missing" in s.migration_log and "2 tet domain(s)" in s.migration_log


def test_legacy_object_saved_in_edit_mode_keeps_the_migrated_markers(tmp_path):
    legacy_cube([1] * 4 + [2] * 4 + [0] * 4,
                [{"name": "1", "boundary_id": 1, "boundary_name": "a", "marker": 30},
                 {"name": "2", "boundary_id": 2, "boundary_name": "b", "marker": 40}],
                colors={1: (1, 0, 0, 1), 2: (0, 1, 0, 1)})
    path = save_legacy(tmp_path, edit=bpy.data.objects["cell"])
    bpy.ops.wm.open_mainfile(filepath=path)
    obj = bpy.data.objects["cell"]
    assert obj.mode == 'EDIT'
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode='OBJECT')                   # the edit mesh is written back
    assert mesh_io.read_markers(obj.data).tolist() == [30] * 4 + [40] * 4 + [0] * 4
    assert "gamer_marker_color" in obj.data.color_attributes


def test_a_newer_blendgamer2_layout_is_migrated_with_a_note(tmp_path):
    legacy_cube([1] * 12, [{"name": "1", "boundary_id": 1, "boundary_name": "a", "marker": 5}],
                version="(2, 1, 0)")
    bpy.ops.wm.open_mainfile(filepath=save_legacy(tmp_path))
    assert "newer than the last known layout" in bpy.context.scene.gamer.migration_log
    assert mesh_io.read_markers(bpy.data.objects["cell"].data).tolist() == [5] * 12


def test_the_file_open_when_the_add_on_is_enabled_is_migrated_by_the_timer():
    legacy_cube([1] * 12, [{"name": "1", "boundary_id": 1, "boundary_name": "a", "marker": 6}])
    for block in (bpy.context.scene, bpy.data.objects["cell"]):
        if "schema_version" in block.gamer.keys():
            del block.gamer["schema_version"]
    assert bpy.app.timers.is_registered(metadata.migrate_open_file)
    assert metadata.migrate_open_file() is None              # what the timer runs, once
    assert mesh_io.read_markers(bpy.data.objects["cell"].data).tolist() == [6] * 12
    assert bpy.context.scene.gamer.schema_version == 1
