"""Screenshots of the cut-away after a Tetrahedralize run (for docs/blender-tetrahedralization.md).

Not a test; make_cutaway_screenshots.sh runs it in a virtual X server (Debian package xvfb):

    blender --factory-startup --enable-event-simulate -P screenshot_tet_cutaway.py -- OUT.png MODE

MODE is MIN_DIHEDRAL or REGION (the colour mode). The script tetrahedralizes a cytosol sphere
around an organelle with Cut-Away After Run on, then turns and moves the cut plane as a user would and
leaves the new cut to the live update (the depsgraph handler and its timer, in the real event
loop). It prints `CUT <kept tets before> -> <after>` so the log shows the cut followed the plane.
An Image Editor split off the viewport shows the tet quality histogram image.
"""
import os
import sys

import bpy
from mathutils import Euler

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common as shot  # noqa: E402

OUT, MODE = shot.arguments()[:2]
# The Cut-Away sub-panel is at the bottom of Tetrahedralization.
shot.fold_panels_above_tetrahedralization()
shot.start_addon()


def image_editor(win, area, image_name):
    """The lower third of the 3D viewport split off as an Image Editor showing the image."""
    with bpy.context.temp_override(window=win, screen=win.screen, area=area):
        bpy.ops.screen.area_split(direction='HORIZONTAL', factor=0.3)
    lower = min((a for a in win.screen.areas if a.type == 'VIEW_3D'), key=lambda a: a.y)
    lower.type = 'IMAGE_EDITOR'
    lower.spaces.active.image = bpy.data.images[image_name]

    def fit():
        region = next(r for r in lower.regions if r.type == 'WINDOW')
        with bpy.context.temp_override(window=win, area=lower, region=region):
            bpy.ops.image.view_all(fit_view=True)
    bpy.app.timers.register(fit, first_interval=0.5)   # once the new area has its size


def setup():
    win, area = shot.sidebar_view()
    with bpy.context.temp_override(window=win, area=area):
        cell = shot.sphere_for_cube("Cytosol", 3, 2.0)
        ball = shot.ico_sphere("Organelle", 3, 0.9, location=(0.5, 0.2, 0.1))
        tet = shot.cell_with_organelle(cell, ball, 0.002)
        tet.use_max_volume, tet.max_volume = True, 0.01
        cutaway = bpy.context.scene.gamer_cutaway
        cutaway.after_run = True
        cutaway.color_by = MODE
        bpy.ops.gamer.tetrahedralize()
        for o in (cell, ball):
            o.hide_set(True)
        before = cutaway.kept_cells
        # What a user does with R and G: the arrow turned towards the viewer (a little to the side,
        # to see into the depth), the plane pushed back into the organelle.
        view = area.spaces.active.region_3d.view_rotation
        plane = cutaway.plane
        plane.rotation_euler = (view @ Euler((0.0, 0.6, 0.0)).to_quaternion()).to_euler()
        plane.location = (0.3, 0.3, 0.0)
        area.spaces.active.region_3d.view_distance = 6.5
        image_editor(win, area, "GAMer Tet Quality Histogram")
        area.spaces.active.overlay.show_floor = False

    def report():
        print("CUT", before, "->", cutaway.kept_cells, "|", cutaway.status)
        return None
    bpy.app.timers.register(report, first_interval=1.0)
    return None


shot.run(setup, OUT, sidebar_scroll=22)
