"""Imports a molecule through File > Import > Molecule as GAMer surface in a real Blender window,
adds an enclosing box around it (shown as wireframe) and saves a screenshot (for
docs/images/import-molecule.png). Not a test: make_import_screenshot.sh runs it in a virtual X
server (xvfb-run):

    blender --factory-startup -P screenshot_import.py -- OUT.png PDB

(The file browser itself does not open from a timer under xvfb, so the picture shows the result.)
"""
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common as shot  # noqa: E402

OUT, PDB = shot.arguments()[:2]
shot.start_addon()


def run():
    for obj in list(bpy.data.objects):          # the startup cube, camera and light
        bpy.data.objects.remove(obj)
    win, area, region = shot.view3d()
    with bpy.context.temp_override(window=win, area=area, region=region):
        bpy.ops.import_scene.gamer_molecule(filepath=PDB, method='SES', spacing=0.5)
        molecule = bpy.context.active_object
        bpy.ops.gamer.add_enclosing_domain(shape='BOX', relative=True, margin=0.3,
                                          edge_length=4.0)
        box = bpy.context.active_object
        box.display_type = 'WIRE'
        bpy.ops.view3d.view_selected()
        for other in bpy.context.view_layer.objects:
            other.select_set(False)
        molecule.select_set(True)
        bpy.context.view_layer.objects.active = molecule
    area.spaces.active.shading.type = 'SOLID'
    for a in win.screen.areas:
        a.tag_redraw()
    return None


shot.run(run, OUT, gamer_tab=False)
