"""The size field on the cell workflow's problem (issue 21): with the tetrahedra growing away from the
membranes, the dolfinx solve of docs/examples (reaction_diffusion.solve, the workflow's parameters) gives
the same answer within 1 % as on a mesh that is as fine as the membrane everywhere, on at least 2x fewer
tetrahedra.

The reference mesh does not use the size field: TetGen's global volume bound (max_volume) set to the
volume of a regular tetrahedron with the membrane's mean edge length. The answer is the mean concentration
on the t-tubule membrane at the last step, where the influx enters (the total amount is no test: the
balance makes it depend on the membrane area alone, which both meshes share). A smaller case than the
workflow's tests (a coarser t-tubule in a tighter box) keeps the fine reference cheap;
bench/bench_size_field.py runs the workflow test's own case and docs/tetrahedralization.md has its figures."""
import pytest

import pygamer
from cell_size_case import CRU, cell_domains, membrane_mean, regular_volume

pytest.importorskip("dolfinx", reason="python3-dolfinx is not installed (see .ci/packages.txt)")
pytestmark = pytest.mark.skipif(not CRU.exists(), reason=f"test data {CRU} not found (GAMER_DATA_DIR)")

CASE = {"coarsen_iterations": 6, "margin": 0.05, "box_edge_factor": 1.5}
SOLVE = {"D": 30.0, "tau": 500.0, "J_in": 0.5, "dt": 100.0, "steps": 6}   # cell_workflow's, 6 steps
GRADATION = 1.3


def test_the_answer_changes_by_less_than_one_percent_on_half_the_tetrahedra(tmp_path):
    surfaces, h0 = cell_domains(**CASE)
    fine, _ = pygamer.tetrahedralize(surfaces, max_volume=regular_volume(h0))
    graded, stats = pygamer.tetrahedralize(surfaces, size_field={"gradation": GRADATION})
    assert "m" in stats["switches"]
    r_fine = membrane_mean(fine, tmp_path / "fine", **SOLVE)
    r_graded = membrane_mean(graded, tmp_path / "graded", **SOLVE)
    u_fine, u_graded = r_fine["membrane_mean"], r_graded["membrane_mean"]
    print(f"cells {fine.n_cells} -> {graded.n_cells} ({fine.n_cells / graded.n_cells:.2f}x fewer); membrane mean u "
          f"{u_fine:.6g} -> {u_graded:.6g} ({100 * (u_graded / u_fine - 1):+.3f} %)")
    assert u_fine > 0
    assert fine.n_cells >= 2 * graded.n_cells
    assert u_graded == pytest.approx(u_fine, rel=0.01)
    # The membrane is the same surface in both (TetGen keeps it), so the areas agree to round-off.
    assert r_graded["membrane_area"] == pytest.approx(r_fine["membrane_area"], rel=1e-9)
