"""stats["bounds"] of tetrahedralize: whether the asked quality bounds hold, checked against the dihedral
angles and radius-edge ratios computed here from the returned coordinates (numpy, not the core)."""
import numpy as np
import pytest

import pygamer
from pygamer import _core
from tet_meshes import box, icosphere


def min_dihedral_per_cell(V, T):
    """Smallest of the 6 dihedral angles per cell, degrees: at edge (i, j) the angle between the two other
    corners' components orthogonal to the edge."""
    P = V[T]
    out = np.full(len(T), 180.0)
    for i, j, k, l in [(0, 1, 2, 3), (0, 2, 1, 3), (0, 3, 1, 2), (1, 2, 0, 3), (1, 3, 0, 2), (2, 3, 0, 1)]:
        e = P[:, j] - P[:, i]
        e /= np.linalg.norm(e, axis=1, keepdims=True)
        u, w = P[:, k] - P[:, i], P[:, l] - P[:, i]
        u -= np.einsum("ij,ij->i", u, e)[:, None] * e
        w -= np.einsum("ij,ij->i", w, e)[:, None] * e
        c = np.einsum("ij,ij->i", u, w) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        out = np.minimum(out, np.degrees(np.arccos(np.clip(c, -1, 1))))
    return out


def radius_edge_per_cell(V, T):
    """Circumradius (the point equidistant from the 4 corners, solved as a linear system) / shortest edge."""
    P = V[T]
    A = 2 * (P[:, 1:] - P[:, :1])
    b = (P[:, 1:] ** 2).sum(2) - (P[:, :1] ** 2).sum(2)
    centre = np.linalg.solve(A, b[..., None])[..., 0]
    R = np.linalg.norm(centre - P[:, 0], axis=1)
    edges = [np.linalg.norm(P[:, j] - P[:, i], axis=1) for i in range(4) for j in range(i + 1, 4)]
    return R / np.min(edges, axis=0)


def cell_in_box():
    return [dict(box((-2, -2, -2), (2, 2, 2), 5), marker=1), dict(icosphere((0, 0, 0), 1.0, 2, 7), marker=2)]


@pytest.mark.parametrize("angle,ratio", [(5.0, 2.0), (10.0, 1.3), (18.0, 1.3)])
def test_report_agrees_with_the_cells(angle, ratio):
    mesh = _core.tetrahedralize(cell_in_box(), min_dihedral_angle=angle, max_radius_edge_ratio=ratio)
    V, T = mesh["vertices"], mesh["cells"]
    dh, re = min_dihedral_per_cell(V, T), radius_edge_per_cell(V, T)
    b = mesh["stats"]["bounds"]
    assert b["asked_min_dihedral"] == angle and b["asked_max_radius_edge"] == ratio
    assert b["min_dihedral"] == pytest.approx(dh.min(), abs=1e-6)
    assert b["max_radius_edge"] == pytest.approx(re.max(), rel=1e-6)
    assert b["cells_below_dihedral"] == int((dh < angle).sum())
    assert b["cells_above_radius_edge"] == int((re > ratio).sum())
    assert b["met"] == bool((dh >= angle).all() and (re <= ratio).all())
    assert (b["message"] == "") == b["met"]
    if not b["met"]:
        bad = np.flatnonzero((dh < angle) | (re > ratio))
        on_surface = np.isin(T[bad], np.unique(mesh["faces"])).any(axis=1)
        assert b["bad_cells_on_surface"] == int(on_surface.sum())
        assert "the mesh misses the asked quality bounds" in b["message"]
        assert f"cell {b['worst_cell']} at" in b["message"]
        assert np.allclose(b["worst_centroid"], V[T[b["worst_cell"]]].mean(axis=0))


def test_18_degrees_is_reported_as_missed():
    # TetGen 1.5 does not reach an 18 degree minimum dihedral angle on a sphere in a 12-triangle box (which
    # Keep Input Surface does not let it refine; higher bounds make TetGen 1.5 loop): the report says so.
    _, stats = pygamer.tetrahedralize([pygamer.SurfaceMesh.from_arrays(**{k: d[k] for k in ("V", "F", "markers")})
                                       for d in cell_in_box()], min_dihedral_angle=18.0)
    assert not stats["bounds"]["met"]
    assert "min dihedral angle" in stats["bounds"]["message"]


def test_no_bounds_without_quality():
    mesh = _core.tetrahedralize(cell_in_box(), quality=False)
    assert "bounds" not in mesh["stats"]


def test_optimization_max_dihedral_reaches_tetgen_and_is_checked():
    mesh = _core.tetrahedralize(cell_in_box(), optimization_max_dihedral=140.0)
    assert "o/140" in mesh["stats"]["switches"]
    with pytest.raises(ValueError, match=r"optimization_max_dihedral must be in \[90, 180\] degrees, got 185"):
        _core.tetrahedralize(cell_in_box(), optimization_max_dihedral=185.0)
