"""The seed's protein workflow (docs/examples/protein_workflow.py) at a reduced size, every output
read back by its real reader."""
import json
import os
import pathlib
import sys

import numpy as np
import pytest

import pygamer

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
sys.path.insert(0, str(SOURCE / "docs" / "examples"))
import protein_workflow as wf  # noqa: E402


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("protein")
    summary = wf.run(SOURCE / "docs/examples/data/2jho.pdb", out, spacing=2.0, margin=0.2, box_edge_length=3.0,
                     log=lambda line: None)
    return out, summary


def test_main_jobs_conditioning_at_one_angstrom_leaves_no_angle_below_twenty_degrees():
    # The README's main job (1 A grid, the workflow's conditioning with Blender's float32 rounding
    # after every step): issue 21 asks for a smallest angle of at least 20 degrees (so no face below
    # 15) and no self-intersection. It ended at 11.1 degrees with 3 faces below 15 while the SES kept
    # the exact grid crossings, whose sub-voxel folds no step could remove.
    protein, _ = pygamer.molecular_surface(SOURCE / "docs/examples/data/2jho.pdb", "ses", spacing=1.0,
                                           keep_cavities=False)
    protein = wf.condition(wf.stored(protein, True), blender_precision=True)
    assert wf.min_angle(protein) >= 20.0
    assert len(pygamer.self_intersections(protein)) == 0


def test_surface_is_a_closed_oriented_hole_and_tets_fill_the_box_around_it(run):
    out, summary = run
    protein = pygamer.read(out / "2jho_surface.ply")
    t = protein.topology()
    assert t["closed"] and t["manifold"] and t["consistently_oriented"]
    assert set(protein.markers.tolist()) == {wf.PROTEIN_MARKER}
    markers = summary["tets"]["face_markers"]
    # The surface is kept (TetGen Y), so every protein face is a marked boundary face of the tets.
    assert set(markers) == {wf.PROTEIN_MARKER, wf.BOX_MARKER}
    assert markers[wf.PROTEIN_MARKER] == protein.n_faces


def test_exports_are_read_back_by_meshio_and_dolfinx(run):
    out, summary = run
    meshio = pytest.importorskip("meshio")
    n_vertices, n_cells = summary["tets"]["vertices"], summary["tets"]["cells"]
    vtu = meshio.read(out / "2jho.vtu")
    assert len(vtu.points) == n_vertices
    assert sum(len(c.data) for c in vtu.cells if c.type == "tetra") == n_cells
    msh = meshio.read(out / "2jho.msh")
    assert sum(len(c.data) for c in msh.cells if c.type == "tetra") == n_cells
    triangles = np.concatenate([d for c, d in zip(msh.cells, msh.cell_data["gmsh:physical"]) if c.type == "triangle"])
    assert set(np.unique(triangles).tolist()) == {wf.PROTEIN_MARKER, wf.BOX_MARKER}
    pytest.importorskip("dolfinx")
    sys.path.insert(0, str(SOURCE / "docs" / "examples"))
    import reaction_diffusion
    domain, facets = reaction_diffusion.read_mesh(out / "2jho.xdmf")
    assert domain.topology.index_map(3).size_local == n_cells
    assert set(np.unique(facets.values).tolist()) == {wf.PROTEIN_MARKER, wf.BOX_MARKER}


def test_reports_and_plots_are_written(run):
    out, _ = run
    report = json.loads((out / "2jho_surface_report.json").read_text())
    assert report  # a dict of the analysis sections
    assert list(out.glob("2jho_surface_report*.png")) and list(out.glob("2jho_tet_quality*.png"))
    tq = json.loads((out / "2jho_tet_quality.json").read_text())
    assert tq["num_inverted"] == 0 and tq["min_dihedral"] > 0
