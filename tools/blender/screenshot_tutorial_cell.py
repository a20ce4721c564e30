"""Clicks through docs/tutorial-cell.md (the t-tubule of shared/data/cell_meshes/cru_ttubule) in a
real Blender window and saves one screenshot per step into OUT_DIR (docs/images/tutorial-cell).
Not a test; make_tutorial_screenshots.sh runs it under xvfb-run:

    blender --factory-startup --enable-event-simulate -P screenshot_tutorial_cell.py -- \
        OUT_DIR single-TT.off TET_DIR

The surface is imported with File > Import > Surface mesh as GAMer, straight from the OFF file.
"""
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import screenshot_tutorial_steps as steps  # noqa: E402
from screenshot_tutorial_steps import (BOX_COLOUR, MARKING, QUALITY,  # noqa: E402
                                       SURFACE_COLOUR as MEMBRANE_COLOUR, TETRAHEDRALIZATION,
                                       frame, select_only)

tour, OFF, TET_DIR = steps.start_tutorial()
MEMBRANE_MARKER, BOX_MARKER = 30, 10
objects = {}


def import_off():
    bpy.ops.import_scene.gamer_surface(filepath=OFF)
    tt = objects["tt"] = bpy.context.active_object
    frame(tt)


def smooth_and_check():
    """Smooth 10, then the quality checks (step 3)."""
    tt = objects["tt"]
    select_only(tt)
    bpy.ops.gamer.smooth_surface(iterations=10)
    steps.check_mesh(tt)


def condition_and_check():
    """Coarse Dense 3, Smooth 10, Normal Smooth, then the quality checks (step 3)."""
    tt = objects["tt"]
    select_only(tt)
    bpy.ops.gamer.coarsen_dense(iterations=3)
    bpy.ops.gamer.smooth_surface(iterations=10)
    bpy.ops.gamer.normal_smooth()
    steps.check_mesh(tt)


def mark_membrane():
    steps.mark_all_faces(objects["tt"], "membrane", MEMBRANE_MARKER, MEMBRANE_COLOUR)
    frame(objects["tt"])


def enclosing_box():
    objects["box"] = steps.enclosing_box(objects["tt"], margin=0.2, edge_length=12.0,
                                         marker=BOX_MARKER, boundary_name="cell boundary")


def tet_settings():
    steps.tet_settings(TET_DIR, "ttubule", ("write_xdmf", "write_vtu"))
    select_only(objects["box"])


tour.call(steps.empty_scene)
tour.call(steps.open_import_menu)
tour.shot("01-file-import-menu")
tour.call(steps.close_menu)
tour.call(import_off)
tour.call(lambda: steps.check_mesh(objects["tt"]))
tour.panel(QUALITY)
tour.shot("02-check-topology")
tour.call(smooth_and_check)
tour.shot("03-smooth")
tour.call(condition_and_check)
tour.shot("04-conditioned")
tour.call(mark_membrane)
tour.panel(MARKING)
tour.shot("05-membrane-marker")
tour.call(enclosing_box)
tour.panel(TETRAHEDRALIZATION)
tour.shot("06-enclosing-box")
tour.call(lambda: steps.add_domains(objects["box"], objects["tt"]))
tour.shot("07-domains")
tour.call(tet_settings)
tour.panel(TETRAHEDRALIZATION)
tour.scroll(8)
steps.queue_tetrahedralize(tour, "08-tetrahedralizing", "09-tetrahedralized")
tour.call(lambda: steps.show_result((objects["tt"], objects["box"]),
                                    (("membrane", MEMBRANE_MARKER, MEMBRANE_COLOUR),
                                     ("cell boundary", BOX_MARKER, BOX_COLOUR))))
tour.shot("10-result")
tour.start()
