"""Opens the GAMer sidebar in a real Blender window and saves a screenshot (for the docs).

Not a test: make_screenshot.sh runs it in a virtual X server (xvfb-run):

    blender --factory-startup --enable-event-simulate -P screenshot_sidebar.py -- OUT.png
"""
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common as shot  # noqa: E402

OUT = shot.arguments()[0]
shot.start_addon()


def setup():
    win, area = shot.sidebar_view()
    obj = bpy.data.objects["Cube"]          # the factory-startup cube: 6 quads
    with bpy.context.temp_override(window=win, area=area, active_object=obj, object=obj):
        bpy.ops.gamer.check_topology()
    return None


shot.run(setup, OUT)
