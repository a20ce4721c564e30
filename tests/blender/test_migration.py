"""Versioned metadata: the fixtures of every past schema open with nothing lost, migration is
idempotent and logged, a file from a newer add-on is left untouched and read-only."""
import json
import os

import bpy
import numpy as np
import pytest

from blendgamer import markers, metadata, migrate_blendgamer2, mesh_io, properties
from helpers import CUBE_F, CUBE_V, add_object

FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fixtures")


def load_fixture(name):
    with open(os.path.join(FIXTURES, name + ".expected.json")) as f:
        expected = json.load(f)
    bpy.ops.wm.open_mainfile(filepath=os.path.join(FIXTURES, name + ".blend"))
    return expected


def save_raw(path):
    """Saves without the save_pre stamp (to write files with an old or foreign schema)."""
    handlers = bpy.app.handlers.save_pre
    handlers.remove(metadata.on_save_pre)
    try:
        bpy.ops.wm.save_as_mainfile(filepath=str(path), compress=True)
    finally:
        handlers.append(metadata.on_save_pre)


def test_every_past_schema_has_a_fixture_and_a_step():
    assert metadata.SCHEMA_VERSION == 1
    for v in range(metadata.SCHEMA_VERSION + 1):
        name = "schema0_skeleton" if v == 0 else f"schema{v}"
        assert os.path.isfile(os.path.join(FIXTURES, name + ".blend")), name
    assert sorted(metadata.SCENE_STEPS) == list(range(metadata.SCHEMA_VERSION))
    assert sorted(metadata.OBJECT_STEPS) == list(range(metadata.SCHEMA_VERSION))


def test_schema1_fixture_opens_with_nothing_lost():
    exp = load_fixture("schema1")
    scene = bpy.context.scene
    assert scene.gamer.schema_version == 1 and metadata.read_only_reason() is None
    assert scene.gamer.migration_log == ""                  # nothing needed migrating
    obj = bpy.data.objects[exp["object"]]
    g = obj.gamer
    assert g.schema_version == 1
    assert [(b.name, b.marker, b.applied_marker) for b in g.boundaries] == \
        [(b["name"], b["marker"], b["marker"]) for b in exp["boundaries"]]
    for b, e in zip(g.boundaries, exp["boundaries"]):
        assert tuple(b.color) == pytest.approx(e["color"], abs=1e-6)
    assert g.active_boundary_index == exp["active_boundary_index"]
    assert mesh_io.read_markers(obj.data).tolist() == exp["face_markers"]
    for name, d in exp["domains"].items():
        dom = bpy.data.objects[name].gamer.domain
        for k, v in d.items():
            got = getattr(dom, k)
            if k == "region_point":
                assert (got.name if got else None) == v
            elif isinstance(v, float):
                assert got == pytest.approx(v)
            else:
                assert got == v, (name, k)
    assert tuple(bpy.data.objects["seed"].location) == pytest.approx(exp["seed_location"])
    # Still editable: the boundary operators work on it.
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.gamer.boundary_add() == {'FINISHED'}
    assert g.boundaries[-1].marker == 100                   # after 99


def test_schema0_skeleton_fixture_is_upgraded_and_keeps_the_topology_report():
    exp = load_fixture("schema0_skeleton")
    scene = bpy.context.scene
    assert scene.gamer.schema_version == 1
    assert scene.gamer.select_offenders is exp["scene"]["select_offenders"]
    obj = bpy.data.objects[exp["object"]]
    assert obj.gamer.schema_version == 1
    for k, v in exp["topology"].items():
        assert getattr(obj.gamer.topology, k) == v, k
    assert len(obj.gamer.boundaries) == 0 and not obj.gamer.domain.is_domain


def test_migration_is_idempotent():
    load_fixture("schema1")
    assert metadata.migrate_file() == []
    obj = bpy.data.objects["membrane"]
    before = ([(b.name, b.marker) for b in obj.gamer.boundaries],
              mesh_io.read_markers(obj.data).tolist())
    assert metadata.migrate_file() == []
    assert ([(b.name, b.marker) for b in obj.gamer.boundaries],
            mesh_io.read_markers(obj.data).tolist()) == before


def test_save_stamps_new_data_with_the_current_schema(tmp_path):
    obj = add_object("cube", CUBE_V, CUBE_F)
    obj.gamer.domain.is_domain = True                       # a plain property edit: no stamp yet
    assert obj.gamer.schema_version == 0
    path = tmp_path / "new.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    assert obj.gamer.schema_version == 1 and bpy.context.scene.gamer.schema_version == 1
    bpy.ops.wm.open_mainfile(filepath=str(path))
    assert bpy.data.objects["cube"].gamer.schema_version == 1
    assert bpy.data.objects["cube"].gamer.domain.is_domain


def _newer_file(tmp_path):
    obj = add_object("cube", CUBE_V, CUBE_F)
    bpy.ops.gamer.boundary_add()
    markers.write_face_markers(obj, np.array([1] * 6 + [0] * 6, dtype=np.int32))
    obj.gamer.schema_version = metadata.SCHEMA_VERSION + 1
    bpy.context.scene.gamer.schema_version = metadata.SCHEMA_VERSION + 1
    bpy.context.scene.gamer["future_setting"] = 42          # data this add-on does not know
    path = tmp_path / "newer.blend"
    save_raw(path)
    return path


def test_a_newer_file_opens_read_only_with_a_warning_and_is_not_changed(tmp_path, capsys):
    path = _newer_file(tmp_path)
    capsys.readouterr()
    bpy.ops.wm.open_mainfile(filepath=str(path))
    out = capsys.readouterr().out
    assert "written by a newer GAMer add-on (metadata schema 2" in out
    reason = metadata.read_only_reason()
    assert reason and "read-only" in reason
    scene, obj = bpy.context.scene, bpy.data.objects["cube"]
    assert scene.gamer.schema_version == 2 and obj.gamer.schema_version == 2
    assert scene.gamer.migration_log == ""                  # nothing written
    assert scene.gamer["future_setting"] == 42
    bpy.context.view_layer.objects.active = obj
    for op in (bpy.ops.gamer.boundary_add, bpy.ops.gamer.boundary_remove,
               bpy.ops.gamer.show_marker_colors, bpy.ops.gamer.domain_remove_all,
               bpy.ops.gamer.check_topology):
        assert not op.poll()
    with pytest.raises(RuntimeError, match="newer GAMer add-on"):
        bpy.ops.gamer.boundary_add()
    obj.gamer.boundaries[0].marker = 5                      # refused in the update callback
    assert obj.gamer.boundaries[0].marker == 1
    assert obj.gamer.boundary_message == ""
    assert mesh_io.read_markers(obj.data).tolist() == [1] * 6 + [0] * 6
    # Saving keeps the newer stamps (never downgraded).
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "again.blend"))
    assert scene.gamer.schema_version == 2 and obj.gamer.schema_version == 2


def test_opening_an_older_file_after_a_newer_one_clears_the_read_only_state(tmp_path):
    bpy.ops.wm.open_mainfile(filepath=str(_newer_file(tmp_path)))
    assert metadata.read_only_reason()
    load_fixture("schema1")
    assert metadata.read_only_reason() is None


def test_handlers_are_persistent_and_removed_on_unregister():
    assert metadata.on_load_post in bpy.app.handlers.load_post
    assert metadata.on_save_pre in bpy.app.handlers.save_pre
    assert hasattr(metadata.on_load_post, "_bpy_persistent")   # set by @persistent
    import blendgamer
    blendgamer.unregister()
    try:
        assert metadata.on_load_post not in bpy.app.handlers.load_post
        assert metadata.on_save_pre not in bpy.app.handlers.save_pre
    finally:
        blendgamer.register()


def test_no_property_uses_a_name_blendgamer2_stored_in_the_same_groups():
    scene_props = set(properties.GAMerSceneSettings.bl_rna.properties.keys())
    object_props = set(properties.GAMerObjectProperties.bl_rna.properties.keys())
    assert not scene_props & migrate_blendgamer2.RESERVED_SCENE_KEYS
    assert not object_props & migrate_blendgamer2.RESERVED_OBJECT_KEYS


def test_version_strings_parse():
    p = migrate_blendgamer2.parse_version
    assert p("(2, 0, 3)") == (2, 0, 3) and p("2.0.8") == (2, 0, 8) and p("abc") is None


def test_colour_edit_in_a_newer_file_writes_nothing(tmp_path):
    bpy.ops.wm.open_mainfile(filepath=str(_newer_file(tmp_path)))
    obj = bpy.data.objects["cube"]

    def colours():
        attr = obj.data.color_attributes[markers.COLOR_ATTRIBUTE]
        c = np.empty(len(obj.data.loops) * 4, dtype=np.float32)
        attr.data.foreach_get("color", c)
        return c
    before = colours()
    obj.gamer.boundaries[0].color = (0.0, 1.0, 0.0, 1.0)
    assert np.array_equal(colours(), before)


def test_objects_with_only_this_add_ons_data_are_stamped_on_save(tmp_path):
    obj = add_object("cube", CUBE_V, CUBE_F)
    obj.gamer.domain.region_marker = 4                      # a property edit: no stamp yet
    assert obj.gamer.schema_version == 0
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "s.blend"))
    assert obj.gamer.schema_version == 1
