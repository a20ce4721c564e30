"""Add-on registration, metadata and the GAMer sidebar panels."""
import os
import re
import tomllib

import bpy
import pygamer
import pytest

import blendgamer
from blendgamer import _pygamer, info, panels

ADDON_DIR = os.path.dirname(blendgamer.__file__)


def test_bl_info_manifest_and_info_panel_versions_agree():
    assert blendgamer.bl_info["blender"] >= (3, 4, 0)
    assert blendgamer.bl_info["version"] == (0, 1, 0) == info.ADDON_VERSION
    with open(os.path.join(ADDON_DIR, "blender_manifest.toml"), "rb") as f:
        manifest = tomllib.load(f)
    assert manifest["version"] == "0.1.0"
    assert manifest["id"] == "blendgamer"
    assert manifest["type"] == "add-on"
    assert all(lic.startswith("SPDX:") for lic in manifest["license"])
    # The library's MAJOR.MINOR.PATCH is the add-on's version too (package_addon.py checks it).
    assert re.match(r"\d+\.\d+\.\d+", pygamer.__version__).group(0) == manifest["version"]


def test_sidebar_panels_share_the_gamer_tab():
    expected = ["Surface Mesh Conditioning", "Mesh Quality", "Boundary Marking",
                "Tetrahedralization", "Info"]
    classes = panels._classes
    assert [c.bl_label for c in classes] == expected
    for c in classes:
        assert issubclass(c, panels.GAMerPanelMixin)
        assert (c.bl_space_type, c.bl_region_type, c.bl_category) == ('VIEW_3D', 'UI', "GAMer")
        assert getattr(bpy.types, c.bl_idname).is_registered
    assert [c.bl_order for c in classes] == sorted(c.bl_order for c in classes)


def test_unregister_removes_everything_and_register_again_works():
    blendgamer.unregister()
    assert not hasattr(bpy.types, "GAMER_PT_info")
    assert not hasattr(bpy.types.Object, "gamer")
    assert not hasattr(bpy.types, "GAMER_OT_check_topology")
    blendgamer.register()
    assert hasattr(bpy.types, "GAMER_OT_check_topology")
    assert hasattr(bpy.types.Scene, "gamer")
    assert bpy.context.scene.gamer.ngon_handling == 'TRIANGULATE'


def test_pygamer_is_found_on_sys_path_when_not_bundled():
    assert not os.path.isdir(_pygamer.bundled_dir())     # a source checkout has no copy
    assert _pygamer.load() is pygamer
    assert _pygamer.version() == pygamer.__version__
    assert _pygamer.error() is None


def test_missing_pygamer_gives_a_clear_error(monkeypatch):
    import importlib
    monkeypatch.setattr(_pygamer, "_module", None)
    monkeypatch.setattr(_pygamer, "_error", None)
    real = importlib.import_module

    def fake(name, package=None):
        if name == "pygamer":
            raise ImportError("No module named 'pygamer'")
        return real(name, package)
    monkeypatch.setattr(_pygamer.importlib, "import_module", fake)
    with pytest.raises(_pygamer.PygamerUnavailable, match="install a release zip"):
        _pygamer.load()
    assert _pygamer.version() is None
    # The operator reports it instead of failing with a traceback.
    me = bpy.data.meshes.new("m")
    me.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [(0, 1, 2)])
    obj = bpy.data.objects.new("m", me)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    with pytest.raises(RuntimeError, match="pygamer is not available"):
        bpy.ops.gamer.check_topology()


def test_every_property_has_a_name_and_description():
    from blendgamer import properties
    for cls in properties._classes:
        for prop in cls.bl_rna.properties:
            if prop.identifier in ("rna_type", "name"):
                continue
            assert prop.name, (cls.__name__, prop.identifier)
            assert prop.description, (cls.__name__, prop.identifier)
            if prop.type == 'INT':
                # Bounded: Blender's unbounded default is [-2**31, 2**31 - 1].
                assert prop.hard_min > -2**31, (cls.__name__, prop.identifier)


def test_every_icon_the_add_on_draws_exists_in_this_blender():
    # A missing icon makes layout.label raise on every redraw (the row is drawn empty): the domain
    # list once asked for 'MOD_HOLE', which Blender 3.4 does not have.
    known = {i.identifier for i in
             bpy.types.UILayout.bl_rna.functions["label"].parameters["icon"].enum_items}
    used = set()
    for name in os.listdir(ADDON_DIR):
        if name.endswith(".py"):
            with open(os.path.join(ADDON_DIR, name)) as f:
                used |= set(re.findall(r"icon\s*=\s*'([A-Z0-9_]+)'", f.read()))
    assert used, "no icon found: the pattern no longer matches the add-on's source"
    assert sorted(used - known) == []
