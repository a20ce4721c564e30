"""Screenshot of the Boundary Marking panel with marker colours shown (for docs/markers.md).

Not a test; run in a virtual X server (Debian package xvfb), from the repository root:

    PYTHONPATH=build/python xvfb-run -a -s "-screen 0 1400x1000x24" blender --factory-startup \
        --enable-event-simulate -P tests/blender/screenshot_markers.py -- docs/images/markers-panel.png
"""
import os
import sys

import bpy
import numpy as np

argv = sys.argv[sys.argv.index("--") + 1:]
OUT = os.path.abspath(argv[0])
SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, SRC)
import blendgamer  # noqa: E402
from blendgamer import boundary_ops  # noqa: E402

blendgamer.register()
bpy.context.preferences.view.show_splash = False


def view3d():
    win = bpy.context.window_manager.windows[0]
    area = max((a for a in win.screen.areas if a.type == 'VIEW_3D'),
               key=lambda a: a.width * a.height)
    return win, area


def setup():
    win, area = view3d()
    area.spaces.active.show_region_ui = True
    with bpy.context.temp_override(window=win, area=area):
        bpy.data.objects.remove(bpy.data.objects["Cube"])
        bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=4, radius=1.5)
        obj = bpy.context.active_object
        obj.name = "Cell"
        me = obj.data
        centers = np.array([p.center for p in me.polygons])
        for name, mask, colour in (("membrane_top", centers[:, 2] > 0.6, (0.8, 0.1, 0.1, 1)),
                                   ("membrane_side", np.abs(centers[:, 2]) <= 0.6,
                                    (0.1, 0.7, 0.2, 1)),
                                   ("synapse", centers[:, 0] > 1.2, (0.15, 0.3, 0.9, 1))):
            bpy.ops.gamer.boundary_add()
            b = obj.gamer.boundaries[-1]
            b.name, b.color = name, colour
            b.marker = {"membrane_top": 30, "membrane_side": 40, "synapse": 50}[name]
            mk = boundary_ops.read_face_markers(obj)
            mk[mask] = b.marker
            boundary_ops.write_face_markers(obj, mk)
        obj.gamer.active_boundary_index = 0
        obj.gamer.boundaries[2].marker = 30          # refused: shows the message in the panel
        bpy.ops.gamer.show_marker_colors()
        bpy.ops.object.mode_set(mode='EDIT')
        bpy.ops.mesh.select_all(action='DESELECT')
        bpy.ops.gamer.boundary_select()              # the faces of membrane_top
        area.spaces.active.region_3d.view_distance = 6.0
    return None


def simulate(win, events):
    def step():
        if not events:
            bpy.app.timers.register(shoot, first_interval=1.0)
            return None
        kind, value, x, y = events.pop(0)
        win.event_simulate(kind, value, x=x, y=y)
        return 0.02
    return step


def drive():
    """Clicks down the sidebar's tab column; the last tab hit is GAMer (no API for the tab)."""
    win, area = view3d()
    ui = next(r for r in area.regions if r.type == 'UI')
    x, top = ui.x + ui.width - 9, ui.y + ui.height
    events = []
    for dy in range(60, 330, 8):
        events += [('MOUSEMOVE', 'NOTHING', x, top - dy), ('LEFTMOUSE', 'PRESS', x, top - dy),
                   ('LEFTMOUSE', 'RELEASE', x, top - dy)]
    events += [('MOUSEMOVE', 'NOTHING', 10, 10)]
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
