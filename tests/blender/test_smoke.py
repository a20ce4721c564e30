import bpy

import pygamer


def test_blender_runs_and_imports_pygamer():
    assert bpy.app.version >= (3, 4, 0)
    assert pygamer.__version__.count(".") >= 2
