"""Screenshots of the cut-away after a Tetrahedralize run (for docs/blender-tetrahedralization.md).

Not a test; make_cutaway_screenshots.sh runs it in a virtual X server (Debian package xvfb):

    blender --factory-startup --enable-event-simulate -P screenshot_tet_cutaway.py -- OUT.png MODE

MODE is MIN_DIHEDRAL or REGION (the colour mode). The script tetrahedralizes a cytosol box around
an organelle with Cut-Away After Run on, then turns and moves the cut plane as a user would and
leaves the new cut to the live update (the depsgraph handler and its timer, in the real event
loop). It prints `CUT <kept tets before> -> <after>` so the log shows the cut followed the plane.
The Properties editor shows the tet quality histogram image (an Image Editor).
"""
import os
import sys
import tempfile

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common as shot  # noqa: E402

OUT, MODE = shot.arguments()[:2]
shot.start_addon()


def image_editor(win, image_name):
    """The Properties editor turned into an Image Editor showing the image, zoomed to fit."""
    area = next(a for a in win.screen.areas if a.type == 'PROPERTIES')
    area.type = 'IMAGE_EDITOR'
    area.spaces.active.image = bpy.data.images[image_name]
    region = next(r for r in area.regions if r.type == 'WINDOW')
    with bpy.context.temp_override(window=win, area=area, region=region):
        bpy.ops.image.view_all(fit_view=True)


def setup():
    win, area, _ = shot.view3d()
    area.spaces.active.show_region_ui = True
    with bpy.context.temp_override(window=win, area=area):
        bpy.data.objects.remove(bpy.data.objects["Cube"])
        bpy.ops.mesh.primitive_cube_add(size=4.0)
        box = bpy.context.active_object
        box.name = "Cytosol"
        bpy.ops.object.modifier_add(type='TRIANGULATE')
        bpy.ops.object.modifier_apply(modifier="Triangulate")
        bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3, radius=1.2, location=(0.3, 0, 0))
        ball = bpy.context.active_object
        ball.name = "Organelle"
        for o in (box, ball):
            o.select_set(True)
        bpy.ops.gamer.domain_add_selected()
        ball.gamer.domain.region_marker = 2
        ball.gamer.domain.use_volume_constraint = True
        ball.gamer.domain.volume_constraint = 0.004
        tet = bpy.context.scene.gamer.tet
        tet.output_dir = tempfile.mkdtemp(prefix="cell_")
        tet.file_name = "cell"
        tet.use_max_volume, tet.max_volume = True, 0.05
        cutaway = bpy.context.scene.gamer_cutaway
        cutaway.after_run = True
        cutaway.color_by = MODE
        bpy.ops.gamer.tetrahedralize()
        for o in (box, ball):
            o.hide_set(True)
        before = cutaway.kept_cells
        # What a user does with G and R: the arrow turned towards the viewer, the plane pushed back.
        plane = cutaway.plane
        plane.rotation_euler = (1.2, 0.0, 0.5)
        plane.location = (0.45, 0.2, 0.1)
        image_editor(win, "GAMer Tet Quality Histogram")
        area.spaces.active.region_3d.view_distance = 10.0
        area.spaces.active.overlay.show_floor = False

    def report():
        print("CUT", before, "->", cutaway.kept_cells, "|", cutaway.status)
        return None
    bpy.app.timers.register(report, first_interval=1.0)
    return None


shot.run(setup, OUT)
