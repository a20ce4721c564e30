"""Clicks through docs/tutorial-protein.md in a real Blender window and saves one screenshot per
step into OUT_DIR (docs/images/tutorial-protein). Not a test; make_tutorial_screenshots.sh runs it
under xvfb-run:

    blender --factory-startup --enable-event-simulate -P screenshot_tutorial_protein.py -- \
        OUT_DIR PDB TET_DIR

Every step runs the add-on's real operators with the values the tutorial tells the reader to
enter; the panel of the step is the only GAMer panel open, the object of the step is selected and
the view is fitted to it.
"""
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_tutorial_steps as steps  # noqa: E402
from screenshot_tutorial_steps import (BOX_COLOUR, CONDITIONING, MARKING, QUALITY,  # noqa: E402
                                       SURFACE_COLOUR as PROTEIN_COLOUR, TETRAHEDRALIZATION,
                                       frame, select_only)

tour, PDB, TET_DIR = steps.start_tutorial()
PROTEIN_MARKER, BOX_MARKER = 23, 50
objects = {}


def import_molecule():
    bpy.ops.import_scene.gamer_molecule(filepath=PDB, method='SES', spacing=1.0)
    objects["protein"] = bpy.context.active_object
    frame(objects["protein"])


def condition(op, **options):
    select_only(objects["protein"])
    getattr(bpy.ops.gamer, op)(**options)


def enclosing_box():
    # Edge length 3 A, as the tutorial says (0, automatic, would give about 4.7 A here).
    objects["box"] = steps.enclosing_box(objects["protein"], margin=0.5, edge_length=3.0,
                                         marker=BOX_MARKER, boundary_name="box")


def mark_protein():
    objects["box"].hide_set(True)          # the view is inside the box
    steps.mark_all_faces(objects["protein"], "protein", PROTEIN_MARKER, PROTEIN_COLOUR)
    frame(objects["protein"])


def mark_box():
    bpy.ops.object.mode_set(mode='OBJECT')
    box = objects["box"]
    box.hide_set(False)
    box.gamer.boundaries[0].color = BOX_COLOUR
    select_only(box)
    bpy.ops.gamer.show_marker_colors()
    box.display_type = 'TEXTURED'
    bpy.context.space_data.shading.show_xray = True
    frame(box)


def tet_settings():
    steps.tet_settings(TET_DIR, "2jho", ("write_dolfin", "write_xdmf", "write_vtu", "write_gmsh"))
    bpy.context.space_data.shading.show_xray = False
    objects["box"].display_type = 'WIRE'
    select_only(objects["box"])


tour.call(steps.empty_scene)
tour.call(steps.open_import_menu)
tour.shot("01-file-import-menu")
tour.call(steps.close_menu)
tour.call(import_molecule)
tour.panel(CONDITIONING)
tour.shot("02-imported")
tour.call(condition, "smooth_surface", iterations=10)
tour.shot("03-smooth")
tour.call(condition, "coarsen_dense", iterations=2)
tour.shot("04-coarsen-dense")
tour.call(condition, "smooth_surface", iterations=10)
tour.call(condition, "normal_smooth")
tour.shot("05-smooth-normal-smooth")
tour.call(lambda: steps.check_mesh(objects["protein"]))
tour.panel(QUALITY)
tour.shot("06-mesh-quality")
tour.call(enclosing_box)
tour.panel(TETRAHEDRALIZATION)
tour.shot("07-enclosing-box")
tour.call(lambda: steps.add_domains(objects["box"], objects["protein"]))
tour.shot("08-domains")
tour.call(mark_protein)
tour.panel(MARKING)
tour.shot("09-protein-marker")
tour.call(mark_box)
tour.shot("10-box-marker")
tour.call(tet_settings)
tour.panel(TETRAHEDRALIZATION)
tour.scroll(8)
tour.shot("11-tet-settings")
steps.queue_tetrahedralize(tour, None, "12-tetrahedralized")
tour.call(lambda: steps.show_result((objects["protein"], objects["box"]),
                                    (("protein", PROTEIN_MARKER, PROTEIN_COLOUR),
                                     ("box", BOX_MARKER, BOX_COLOUR))))
tour.shot("13-result")
tour.start()
