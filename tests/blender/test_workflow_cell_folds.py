"""The cell-workflow batch job's clean-up of folds (blendgamer/workflow_cell.py _clean_folds, the
operators' version of cell_workflow.clean_folds): faces left below FOLD_ANGLE at a pleat are cut out
and smoothed as the plain version does; Quality Check's Min Angle setting is put back; a repair that
cannot refill its cut leaves the mesh exactly as it was and says so; a clean surface is left alone."""
import os

import bpy
import numpy as np
import pytest

from blendgamer import _pygamer, mesh_io, workflow_cell
from conftest import SOURCE_DIR
from helpers import add_object, snapshot

pygamer = _pygamer.load()
cw = workflow_cell._load_cell_workflow(os.path.join(SOURCE_DIR, "docs", "examples"), pygamer)


def conditioned_single_tt(data_dir):
    """single-TT (pleats, no intersection) after the workflow's smoothings and coarsening, before the
    clean-up: one face below 15 degrees at a pleat."""
    mesh = pygamer.read(os.path.join(data_dir, "cell_meshes/cru_ttubule/single-TT.off"))
    o = cw.MESH_DEFAULTS
    cw.gamer_sequence(mesh, o["smooth_iterations"], o["coarsen_rate"], o["coarsen_iterations"])
    return mesh


def test_faces_at_a_pleat_are_cut_out_and_smoothed_as_in_the_plain_workflow(data_dir):
    mesh = conditioned_single_tt(data_dir)
    below = cw.faces_below(mesh, cw.FOLD_ANGLE)
    assert below > 0
    obj = add_object("single_tt", mesh.vertices, mesh.faces)
    bpy.context.scene.gamer_quality.min_angle = 22.0
    record = workflow_cell._clean_folds(obj, cw)
    assert bpy.context.scene.gamer_quality.min_angle == pytest.approx(22.0)   # the user's setting is back
    assert record == {"faces_below": below, "faces_below_after": 0}
    a = mesh_io.read_mesh(obj)
    done = pygamer.SurfaceMesh.from_arrays(a.vertices, a.faces)
    assert cw.faces_below(done, cw.FOLD_ANGLE) == 0 and cw.min_angle(done) >= cw.FOLD_ANGLE
    assert done.topology()["closed"] and done.topology()["manifold"]
    assert len(pygamer.self_intersections(done)) == 0
    plain = mesh.copy()
    assert cw.clean_folds(plain).endswith(f"0 faces below {cw.FOLD_ANGLE:g} deg left")
    assert cw.signed_volume(a.vertices, a.faces) == pytest.approx(cw.signed_volume(mesh.vertices, mesh.faces),
                                                                  rel=1e-3)


def test_a_cut_that_cannot_be_refilled_leaves_the_mesh_as_it_was():
    # A flat tetrahedron: its thin faces (6.1 degrees) are all at pleats, so the cut would leave no face.
    V = np.array([[0, 0, 0], [1, 0, 0], [0.5, 0.2, 0], [0.5, 0.05, 0.02]], dtype=float)
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    obj = add_object("flat", V, F)
    before = snapshot(obj)
    record = workflow_cell._clean_folds(obj, cw)
    assert record["faces_below"] == 1
    assert "the repair would leave no face" in record["not_cleaned_up"]
    assert snapshot(obj) == before


def test_a_clean_surface_is_left_alone(data_dir):
    mesh = pygamer.read(os.path.join(data_dir, "cell_meshes/spines/mushroom_spine.stl"))
    obj = add_object("spine", mesh.vertices, mesh.faces)
    before = snapshot(obj)
    assert workflow_cell._clean_folds(obj, cw) == {"faces_below": 0}
    assert snapshot(obj) == before
