"""What the screenshot scripts share (not a test): the add-on from the source tree in a real
Blender window, the main 3D viewport, a click on the sidebar's GAMer tab, and the screenshot.

A script imports it from its own folder, registers its scene set-up and calls run():

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import screenshot_common as shot
    shot.run(setup, out=shot.arguments()[0])
"""
import os
import sys

import bpy

SOURCE = os.environ.get("GAMER_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def arguments():
    """The script's own arguments (after --)."""
    return sys.argv[sys.argv.index("--") + 1:]


def start_addon():
    """Registers blendgamer from the source tree; returns the package."""
    if SOURCE not in sys.path:
        sys.path.insert(0, SOURCE)
    import blendgamer
    blendgamer.register()
    bpy.context.preferences.view.show_splash = False   # the splash would swallow the events
    return blendgamer


def view3d():
    """(window, the largest 3D viewport area, its WINDOW region)."""
    win = bpy.context.window_manager.windows[0]
    area = max((a for a in win.screen.areas if a.type == 'VIEW_3D'), key=lambda a: a.width * a.height)
    return win, area, next(r for r in area.regions if r.type == 'WINDOW')


def _simulate(win, events, then):
    """Feeds (type, value, x, y) events to the window (needs --enable-event-simulate), then `then`."""
    def step():
        if not events:
            bpy.app.timers.register(then, first_interval=1.0)
            return None
        kind, value, x, y = events.pop(0)
        win.event_simulate(kind, value, x=x, y=y)
        return 0.02
    return step


def _click_gamer_tab(then):
    """Selects the GAMer tab: Blender 3.4 has no Python API for the active sidebar tab. The tabs
    (Item, Tool, View, GAMer) stack down the sidebar's right edge with GAMer last, so clicking down
    that column every 8 px leaves GAMer active (clicks below the tabs do nothing). Window
    coordinates count from the bottom left."""
    def drive():
        win, area, _ = view3d()
        area.spaces.active.show_region_ui = True
        ui = next(r for r in area.regions if r.type == 'UI')
        x, top = ui.x + ui.width - 9, ui.y + ui.height
        events = []
        for dy in range(60, 330, 8):
            events += [('MOUSEMOVE', 'NOTHING', x, top - dy), ('LEFTMOUSE', 'PRESS', x, top - dy),
                       ('LEFTMOUSE', 'RELEASE', x, top - dy)]
        events += [('MOUSEMOVE', 'NOTHING', 10, 10)]
        bpy.app.timers.register(_simulate(win, events, then), first_interval=0.2)
        return None
    return drive


def _shoot(out):
    def shoot():
        win, area, _ = view3d()
        with bpy.context.temp_override(window=win, area=area):
            bpy.ops.screen.screenshot(filepath=out)
        print("SCREENSHOT", out)
        bpy.ops.wm.quit_blender()
        return None
    return shoot


def run(setup, out, gamer_tab=True):
    """Runs setup() once the window exists, opens the GAMer tab (unless gamer_tab is False), then
    saves the screenshot to out and quits."""
    shoot = _shoot(os.path.abspath(out))
    bpy.app.timers.register(setup, first_interval=1.0)
    bpy.app.timers.register(_click_gamer_tab(shoot) if gamer_tab else shoot,
                            first_interval=2.5 if gamer_tab else 5.0)
