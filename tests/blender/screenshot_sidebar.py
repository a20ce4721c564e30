"""Opens the GAMer sidebar in a real Blender window and saves a screenshot (for the docs).

Not a test: make_screenshot.sh runs it in a virtual X server (xvfb-run):

    blender --factory-startup --enable-event-simulate -P screenshot_sidebar.py -- OUT.png
"""
import os
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
OUT = argv[0]
SRC = os.environ.get("GAMER_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, SRC)
import blendgamer  # noqa: E402

blendgamer.register()
bpy.context.preferences.view.show_splash = False   # the splash would swallow the events


def view3d():
    win = bpy.context.window_manager.windows[0]
    area = max((a for a in win.screen.areas if a.type == 'VIEW_3D'),
               key=lambda a: a.width * a.height)
    return win, area


def setup():
    win, area = view3d()
    area.spaces.active.show_region_ui = True
    obj = bpy.data.objects["Cube"]          # the factory-startup cube: 6 quads
    with bpy.context.temp_override(window=win, area=area, active_object=obj, object=obj):
        bpy.ops.gamer.check_topology()
    return None


def simulate(win, events):
    """Feeds (type, value, x, y, modifiers) events to the window (needs --enable-event-simulate)."""
    def step():
        if not events:
            bpy.app.timers.register(shoot, first_interval=1.0)
            return None
        kind, value, x, y, mods = events.pop(0)
        win.event_simulate(kind, value, x=x, y=y, **mods)
        return 0.02
    return step


def drive():
    """Selects the GAMer tab (Blender 3.4 has no Python API for the active sidebar tab).
    Window coordinates count from the bottom left."""
    win, area = view3d()
    ui = next(r for r in area.regions if r.type == 'UI')
    # The tabs (Item, Tool, View, GAMer) stack down the sidebar's right edge; GAMer is the last.
    # Click down that column every 8 px: the last tab hit is GAMer, and clicks below the tabs
    # do nothing.
    x = ui.x + ui.width - 9
    top = ui.y + ui.height
    events = []
    for dy in range(60, 330, 8):
        events += [('MOUSEMOVE', 'NOTHING', x, top - dy, {}),
                   ('LEFTMOUSE', 'PRESS', x, top - dy, {}),
                   ('LEFTMOUSE', 'RELEASE', x, top - dy, {})]
    events += [('MOUSEMOVE', 'NOTHING', 10, 10, {})]
    bpy.app.timers.register(simulate(win, events), first_interval=0.2)
    return None


def shoot():
    win, area = view3d()
    with bpy.context.temp_override(window=win, area=area):
        bpy.ops.screen.screenshot(filepath=OUT)
    print("SCREENSHOT", OUT)
    bpy.ops.wm.quit_blender()
    return None


bpy.app.timers.register(setup, first_interval=1.0)
bpy.app.timers.register(drive, first_interval=2.5)
