"""The cell workflow's problem for the size-field comparison (tests/python/test_cell_size_field.py and
bench/bench_size_field.py): the t-tubule of the CRU repaired, conditioned and marked as cell_workflow.py
does it, in its cytosol box, and the dolfinx solve's answer on a tet mesh."""
import os
import pathlib
import sys

import numpy as np

import pygamer

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
DATA = pathlib.Path(os.environ.get("GAMER_DATA_DIR", SOURCE.parent / "shared" / "data"))
CRU = DATA / "cell_meshes" / "cru_ttubule" / "tt-sr-mit.gamer_proc_1.T-Tub_1.obj"
sys.path.insert(0, str(SOURCE / "docs" / "examples"))
import cell_workflow as cw  # noqa: E402


def cell_domains(coarsen_iterations, margin, box_edge_factor):
    """([box, t-tubule] ready for pygamer.tetrahedralize, the t-tubule's mean edge length)."""
    mesh = pygamer.split_components(pygamer.read(CRU))[-1]
    mesh, _ = cw.repair(mesh, cw.MESH_DEFAULTS["min_component_faces"], cw.MESH_DEFAULTS["max_hole_edges"])
    cw.condition(mesh, cw.MESH_DEFAULTS["smooth_iterations"], cw.MESH_DEFAULTS["coarsen_rate"], coarsen_iterations)
    cw.mark_organelles(mesh)
    V, F = mesh.vertices, mesh.faces
    h0 = float(np.linalg.norm(V[F[:, [1, 2, 0]]] - V[F], axis=2).mean())
    box, _ = cw.cytosol_box(mesh, margin, box_edge_factor)
    return [box, mesh], h0


def regular_volume(edge):
    """The volume of a regular tetrahedron with this edge length (the reference mesh's max_volume)."""
    return edge ** 3 / (6 * np.sqrt(2))


def membrane_mean(tets, folder, **solve):
    """The solve's result dict on `tets` (written to folder/mesh.xdmf first); its "membrane_mean" is the
    answer compared: the mean concentration on the t-tubule membrane at the last step."""
    import reaction_diffusion
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    pygamer.write_tet(tets, str(folder / "mesh"), formats=("xdmf",))
    domain, facets = reaction_diffusion.read_mesh(folder / "mesh.xdmf")
    result, _ = reaction_diffusion.solve(domain, facets, cw.TUBULE_MARKER, **solve)
    return result
