"""Screenshot of the Tetrahedralization panel after a run (for docs/blender-tetrahedralization.md).

Not a test; run in a virtual X server (Debian package xvfb), from the repository root:

    PYTHONPATH=build/python xvfb-run -a -s "-screen 0 1400x1900x24" blender --factory-startup \
        --enable-event-simulate -P tools/blender/screenshot_tetrahedralization.py -- \
        /tmp/tet.png

docs/images/tetrahedralization-panel.png is that image cropped to the box (300, 60, 1135, 1490)
(PIL: Image.open("/tmp/tet.png").crop((300, 60, 1135, 1490))). On a loaded machine the run takes
a minute or more (software OpenGL).
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_common as shot  # noqa: E402

OUT = shot.arguments()[0]
shot.fold_panels_above_tetrahedralization()
shot.start_addon()
from blendgamer import markers  # noqa: E402


def mark(obj, name, marker, colour, mask=None):
    with bpy.context.temp_override(active_object=obj, object=obj):
        bpy.context.view_layer.objects.active = obj
        bpy.ops.gamer.boundary_add()
    b = obj.gamer.boundaries[-1]
    b.name, b.color, b.marker = name, colour, marker
    mk = markers.read_face_markers(obj)
    mk[:] = marker if mask is None else np.where(mask, marker, mk)
    markers.write_face_markers(obj, mk)


def setup():
    win, area = shot.sidebar_view()
    with bpy.context.temp_override(window=win, area=area):
        bpy.data.objects.remove(bpy.data.objects["Cube"])
        bpy.ops.mesh.primitive_cube_add(size=4.0, location=(0, 0, 0))
        box = bpy.context.active_object
        box.name = "Cytosol"
        # Sides cut 6 times: with Keep Input Surface TetGen cannot split the 12 triangles of a bare
        # cube, whose tets then miss the asked bounds (the panel would show that warning instead).
        bpy.ops.object.mode_set(mode='EDIT')
        bpy.ops.mesh.subdivide(number_cuts=6)
        bpy.ops.object.mode_set(mode='OBJECT')
        bpy.ops.object.modifier_add(type='TRIANGULATE')
        bpy.ops.object.modifier_apply(modifier="Triangulate")
        mark(box, "outer_membrane", 10, (0.2, 0.5, 0.9, 1))
        ball = shot.ico_sphere("Organelle", 3, 1.0, location=(0.3, 0, 0))
        centers = np.array([p.center for p in ball.data.polygons])
        mark(ball, "organelle_membrane", 20, (0.9, 0.3, 0.1, 1))
        mark(ball, "contact_site", 21, (0.1, 0.8, 0.2, 1), centers[:, 0] > 0.7)
        tet = shot.cell_with_organelle(box, ball, 0.01)
        tet.write_xdmf = tet.write_vtu = tet.write_gmsh = True
        bpy.ops.gamer.tetrahedralize()
        bpy.context.scene.gamer.active_domain_index = bpy.data.objects.find("Organelle")
        box.hide_set(True)
        ball.hide_set(True)
        area.spaces.active.region_3d.view_distance = 11.0
        area.spaces.active.shading.show_xray = True
    return None


shot.run(setup, OUT)
