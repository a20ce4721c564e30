"""blendgamer.compat: each difference between Blender releases, checked in the Blender running."""
import os
import subprocess
import sys
import textwrap
import warnings

import bpy
import pytest

from blendgamer import compat


class _PathHolder(bpy.types.PropertyGroup):
    folder: bpy.props.StringProperty(subtype='DIR_PATH', default="//",
                                     options=compat.blend_relative_path_options())


@pytest.fixture
def path_holder():
    bpy.utils.register_class(_PathHolder)
    bpy.types.Scene.gamer_compat_test = bpy.props.PointerProperty(type=_PathHolder)
    yield bpy.context.scene.gamer_compat_test
    del bpy.types.Scene.gamer_compat_test
    bpy.utils.unregister_class(_PathHolder)


def test_a_path_property_with_the_blend_relative_options_registers_and_keeps_a_relative_path(path_holder):
    # Blender 4.5 warns on "//" without the option; older releases refuse to register it at all
    # (the fixture would fail), so the options must suit the release.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        path_holder.folder = "//meshes/"
    assert path_holder.folder == "//meshes/"
    assert bpy.path.abspath(path_holder.folder).endswith("meshes/")


@pytest.mark.skipif(not compat.is_module(), reason="the bpy module only: Blender the program ends itself")
def test_a_bpy_module_process_ends_with_its_exit_status_and_its_output_after_an_update_callback():
    # One of the failures end_module_process avoids: 4.2 and 4.3 die in Python's shutdown once a
    # property with an update callback was registered, even unregistered again.
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {os.path.dirname(os.path.dirname(compat.__file__))!r})
        import bpy
        from blendgamer import compat
        class Holder(bpy.types.PropertyGroup):
            value: bpy.props.IntProperty(update=lambda self, context: None)
        bpy.utils.register_class(Holder)
        bpy.utils.unregister_class(Holder)
        print("written before the end", end="")
        compat.end_module_process(3)
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.returncode == 3, r.stderr[-2000:]
    assert r.stdout.splitlines()[-1] == "written before the end"   # Blender may log lines first


def test_edge_selection_can_be_written_on_a_mesh_whose_edges_blender_calculated():
    # Blender 5.0 gives a mesh whose edges update(calc_edges=True) made an edge selection layer
    # of the wrong type, and writing edge selection into it crashed Blender (this process).
    me = bpy.data.meshes.new("quad")
    me.vertices.add(4)
    me.vertices.foreach_set("co", [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0])
    me.loops.add(6)
    me.loops.foreach_set("vertex_index", [0, 1, 2, 1, 3, 2])
    me.polygons.add(2)
    me.polygons.foreach_set("loop_start", [0, 3])
    me.polygons.foreach_set("loop_total", [3, 3])
    me.update(calc_edges=True)
    compat.repair_edge_selection(me)
    assert len(me.edges) == 5
    me.edges.foreach_set("select", [True, False, True, False, True])
    me.update()
    assert [e.select for e in me.edges] == [True, False, True, False, True]
    assert me.attributes[".select_edge"].data_type == 'BOOLEAN'
