"""The seed's reaction-diffusion problem (docs/examples/reaction_diffusion.py) on a dolfinx box mesh:
the solver's balance check, and the total amount against the closed-form backward-Euler recurrence."""
import os
import pathlib
import sys

import numpy as np
import pytest

dolfinx = pytest.importorskip("dolfinx", reason="python3-dolfinx is not installed (see .ci/packages.txt)")
from dolfinx import mesh  # noqa: E402
from mpi4py import MPI  # noqa: E402

sys.path.insert(0, str(pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2])) / "docs" / "examples"))
import reaction_diffusion  # noqa: E402


def unit_cube_with_marked_side(marker):
    m = mesh.create_box(MPI.COMM_WORLD, [[0, 0, 0], [1, 1, 1]], [4, 4, 4], mesh.CellType.tetrahedron)
    m.topology.create_connectivity(2, 3)
    side = np.sort(mesh.locate_entities_boundary(m, 2, lambda x: np.isclose(x[0], 0.0)))
    return m, mesh.meshtags(m, 2, side, np.full(len(side), marker, dtype=np.int32))


def test_balance_and_total_amount(tmp_path):
    m, tags = unit_cube_with_marked_side(30)
    J, tau, dt, steps = 2.0, 0.5, 0.1, 8
    r, _ = reaction_diffusion.solve(m, tags, 30, D=1.0, tau=tau, J_in=J, dt=dt, steps=steps, out_dir=tmp_path)
    assert r["membrane_area"] == pytest.approx(1.0, rel=1e-12)
    assert r["max_balance_residual"] < 1e-6
    # Integrating the scheme against v = 1: M_n = (M_{n-1} + dt J A) / (1 + dt / tau), M_0 = 0.
    M = 0.0
    for n in range(1, steps + 1):
        M = (M + dt * J * 1.0) / (1 + dt / tau)
        assert r["amounts"][n] == pytest.approx(M, rel=1e-9)
    assert (tmp_path / "solution.xdmf").exists() and (tmp_path / "balance.json").exists()


def test_unknown_marker_is_a_clear_error():
    m, tags = unit_cube_with_marked_side(30)
    with pytest.raises(ValueError, match="no facet carries marker 31; markers present: \\[30\\]"):
        reaction_diffusion.solve(m, tags, 31)
