"""Domain settings (Object.gamer.domain), the domain list operators and the panel rows."""
import types

import bpy
import pytest

from blendgamer import domain_panel, panels
from blendgamer.domain_props import DEFAULT_VOLUME_CONSTRAINT, domain_settings, scene_domains
from helpers import CUBE_F, CUBE_V, LayoutRecorder, add_object, info_lines


def select_only(*objs):
    for o in bpy.context.scene.objects:
        o.select_set(False)
    for o in objs:
        o.select_set(True)
    bpy.context.view_layer.objects.active = objs[0]


def test_defaults_are_not_a_domain_region_1_no_constraint_no_point():
    obj = add_object("a", CUBE_V, CUBE_F)
    d = obj.gamer.domain
    assert (d.is_domain, d.is_hole, d.region_marker, d.use_volume_constraint) == \
        (False, False, 1, False)
    assert d.volume_constraint == DEFAULT_VOLUME_CONSTRAINT and d.region_point is None
    assert domain_settings(obj) == {"is_hole": False, "marker": 1, "max_volume": None,
                                    "region_point": None}


def test_add_selected_makes_domains_with_unique_region_markers_and_skips_non_meshes(capfd):
    a = add_object("a", CUBE_V, CUBE_F)
    b = add_object("b", CUBE_V + 3, CUBE_F)
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    select_only(a, b, cam)
    capfd.readouterr()
    assert bpy.ops.gamer.domain_add_selected() == {'FINISHED'}
    assert info_lines(capfd) == ["2 domain(s) added: a, b; not meshes, skipped: Cam"]
    assert [o.name for o in scene_domains(bpy.context.scene)] == ["a", "b"]
    assert {a.gamer.domain.region_marker, b.gamer.domain.region_marker} == {1, 2}
    assert not cam.gamer.domain.is_domain
    assert bpy.data.objects[bpy.context.scene.gamer.active_domain_index] == b
    assert a.gamer.schema_version == 1 and bpy.context.scene.gamer.schema_version == 1
    # Adding again changes nothing (already domains keep their marker).
    b.gamer.domain.region_marker = 7
    capfd.readouterr()
    assert bpy.ops.gamer.domain_add_selected() == {'FINISHED'}
    assert info_lines(capfd) == ["0 domain(s) added; not meshes, skipped: Cam"]
    assert b.gamer.domain.region_marker == 7


def test_remove_and_remove_all_keep_the_settings_on_the_object():
    a = add_object("a", CUBE_V, CUBE_F)
    b = add_object("b", CUBE_V + 3, CUBE_F)
    select_only(a, b)
    bpy.ops.gamer.domain_add_selected()
    a.gamer.domain.use_volume_constraint = True
    a.gamer.domain.volume_constraint = 0.5
    bpy.context.scene.gamer.active_domain_index = bpy.data.objects.find("a")
    assert bpy.ops.gamer.domain_remove() == {'FINISHED'}
    assert [o.name for o in scene_domains(bpy.context.scene)] == ["b"]
    assert a.gamer.domain.volume_constraint == 0.5
    assert not bpy.ops.gamer.domain_remove.poll()              # 'a' highlighted, not a domain
    assert bpy.ops.gamer.domain_remove_all() == {'FINISHED'}
    assert scene_domains(bpy.context.scene) == []
    assert not bpy.ops.gamer.domain_remove_all.poll()


def test_domain_settings_give_constraint_and_region_point_world_location():
    obj = add_object("a", CUBE_V, CUBE_F)
    empty = bpy.data.objects.new("seed", None)
    bpy.context.scene.collection.objects.link(empty)
    empty.location = (0.5, 0.25, 0.75)
    bpy.context.view_layer.update()
    d = obj.gamer.domain
    d.is_domain, d.region_marker = True, 12
    d.use_volume_constraint, d.volume_constraint = True, 0.125
    d.region_point = empty
    s = domain_settings(obj)
    assert s["marker"] == 12 and s["max_volume"] == 0.125 and not s["is_hole"]
    assert s["region_point"] == pytest.approx((0.5, 0.25, 0.75))
    d.region_point = add_object("not_empty", CUBE_V, CUBE_F)   # Python bypasses the UI poll
    assert domain_settings(obj)["region_point"] is None


def test_region_point_offers_only_empties():
    from blendgamer.domain_props import GAMerDomain
    prop = GAMerDomain.bl_rna.properties["region_point"]
    assert prop.fixed_type.identifier == "Object"
    from blendgamer.domain_props import _is_empty
    assert _is_empty(None, bpy.data.objects.new("e", None))
    assert not _is_empty(None, add_object("m", CUBE_V, CUBE_F))


def test_domain_list_filter_shows_only_domains_of_the_scene():
    a = add_object("a", CUBE_V, CUBE_F)
    add_object("b", CUBE_V, CUBE_F)
    a.gamer.domain.is_domain = True
    elsewhere = bpy.data.objects.new("elsewhere", bpy.data.meshes.new("x"))
    elsewhere.gamer.domain.is_domain = True                  # not linked to the scene
    stub = types.SimpleNamespace(bitflag_filter_item=1 << 30)
    flags, order = domain_panel.GAMER_UL_domains.filter_items(
        stub, bpy.context, bpy.data, "objects")
    shown = [o.name for o, f in zip(bpy.data.objects, flags) if f]
    assert shown == ["a"] and order == []


@pytest.mark.parametrize("mode", ['OBJECT', 'EDIT'])
def test_panels_draw_every_row_with_existing_properties_and_operators(mode):
    a = add_object("a", CUBE_V, CUBE_F)
    a.gamer.domain.is_domain = True
    bpy.context.scene.gamer.active_domain_index = bpy.data.objects.find("a")
    bpy.ops.gamer.boundary_add()
    bpy.ops.object.mode_set(mode=mode)
    for cls in (panels.GAMER_PT_boundary_marking, panels.GAMER_PT_tetrahedralization):
        log = []
        cls.draw(types.SimpleNamespace(layout=LayoutRecorder(log)), bpy.context)
        ops = {c[1][0] for c in log if c[0] == "operator"}
        if cls is panels.GAMER_PT_boundary_marking:
            assert {"gamer.boundary_add", "gamer.boundary_remove", "gamer.boundary_remove_all",
                    "gamer.show_marker_colors"} <= ops
            if mode == 'EDIT':
                assert {"gamer.boundary_assign", "gamer.boundary_unassign",
                        "gamer.boundary_select", "gamer.select_marked_faces"} <= ops
        else:
            assert {"gamer.domain_add_selected", "gamer.domain_remove",
                    "gamer.domain_remove_all"} <= ops
            props = {c[1][1] for c in log if c[0] == "prop"}
            assert {"is_hole", "region_marker", "use_volume_constraint", "volume_constraint",
                    "region_point"} <= props
