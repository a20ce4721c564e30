"""Screenshot of the Boundary Marking panel with marker colours shown (for docs/markers.md).

Not a test; run in a virtual X server (Debian package xvfb), from the repository root:

    PYTHONPATH=build/python xvfb-run -a -s "-screen 0 1400x1000x24" blender --factory-startup \
        --enable-event-simulate -P tools/blender/screenshot_markers.py -- docs/images/markers-panel.png
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common as shot  # noqa: E402

OUT = shot.arguments()[0]
shot.start_addon()
from blendgamer import markers  # noqa: E402


def setup():
    win, area = shot.sidebar_view()
    with bpy.context.temp_override(window=win, area=area):
        obj = shot.sphere_for_cube("Cell", 4, 1.5)
        centers = np.array([p.center for p in obj.data.polygons])
        for name, mask, colour in (("membrane_top", centers[:, 2] > 0.6, (0.8, 0.1, 0.1, 1)),
                                   ("membrane_side", np.abs(centers[:, 2]) <= 0.6,
                                    (0.1, 0.7, 0.2, 1)),
                                   ("synapse", centers[:, 0] > 1.2, (0.15, 0.3, 0.9, 1))):
            bpy.ops.gamer.boundary_add()
            b = obj.gamer.boundaries[-1]
            b.name, b.color = name, colour
            b.marker = {"membrane_top": 30, "membrane_side": 40, "synapse": 50}[name]
            mk = markers.read_face_markers(obj)
            mk[mask] = b.marker
            markers.write_face_markers(obj, mk)
        obj.gamer.active_boundary_index = 0
        obj.gamer.boundaries[2].marker = 30          # refused: shows the message in the panel
        bpy.ops.gamer.show_marker_colors()
        bpy.ops.object.mode_set(mode='EDIT')
        bpy.ops.mesh.select_all(action='DESELECT')
        bpy.ops.gamer.boundary_select()              # the faces of membrane_top
        area.spaces.active.region_3d.view_distance = 6.0
    return None


shot.run(setup, OUT)
