"""pygamer analysis functions on generated meshes with known answers (no file reader needed)."""
import numpy as np
import pytest

import pygamer


def torus_arrays(R=1.0, r=0.5, nu=120, nv=60):
    i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
    u, v = 2 * np.pi * i / nu, 2 * np.pi * j / nv
    V = np.stack([(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], -1).reshape(-1, 3)
    a, b = i.reshape(-1), j.reshape(-1)
    at = lambda x, y: (x % nu) * nv + (y % nv)  # noqa: E731
    F = np.concatenate([np.stack([at(a, b), at(a + 1, b), at(a + 1, b + 1)], 1),
                        np.stack([at(a, b), at(a + 1, b + 1), at(a, b + 1)], 1)])
    return V, F


def cube_arrays():
    V = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float)
    F = np.array([[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
                  [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]])
    return V, F


@pytest.fixture
def torus():
    return pygamer.SurfaceMesh.from_arrays(*torus_arrays())


def test_cube_quality_geometry_and_thresholds():
    m = pygamer.SurfaceMesh.from_arrays(*cube_arrays())
    q = pygamer.mesh_quality(m, max_angle_deg=89.0, min_angle_deg=46.0)
    assert q["volume"] == pytest.approx(1.0)
    assert q["surface_area"] == pytest.approx(6.0)
    assert np.allclose(q["volume_centroid"], [0.5, 0.5, 0.5])
    assert q["angles_above_max"] == 12 and q["angles_below_min"] == 24
    assert q["angles_deg"].shape == (12, 3)
    assert np.allclose(np.sort(q["angles_deg"], axis=1), [[45, 45, 90]] * 12)
    # Right isosceles triangles: (sqrt2 + 1) / sqrt3.
    assert np.allclose(q["aspect_ratios"], (np.sqrt(2) + 1) / np.sqrt(3))
    assert q["n_edges"] == 18 and q["edges"].shape == (18, 2)
    assert sum(q["valence_counts"] * np.arange(len(q["valence_counts"]))) == 2 * 18


def test_quality_options_are_validated(torus):
    with pytest.raises(ValueError, match=r"^mesh_quality: unknown option 'min_angle' \(valid: angle_bin_deg, "):
        pygamer.mesh_quality(torus, min_angle=10)
    with pytest.raises(ValueError, match="^mesh_quality: wagon_wheel_valence must be >= 1, got 0$"):
        pygamer.mesh_quality(torus, wagon_wheel_valence=0)
    with pytest.raises(TypeError, match="SurfaceMesh"):
        pygamer.mesh_quality(np.zeros((3, 3)))


def test_wagon_wheels_and_degenerate_findings_are_rows():
    # A fan of 10 triangles around vertex 0 (valence 10), one of them a sliver.
    n = 10
    t = 2 * np.pi * np.arange(n) / n
    V = np.vstack([[0, 0, 0], np.stack([np.cos(t), np.sin(t), np.zeros(n)], 1)])
    V[2] = V[1] + 1e-7 * (V[2] - V[1]) / np.linalg.norm(V[2] - V[1])  # tiny edge 1-2
    F = np.array([[0, 1 + k, 1 + (k + 1) % n] for k in range(n)])
    m = pygamer.SurfaceMesh.from_arrays(V, F)
    q = pygamer.mesh_quality(m, wagon_wheel_valence=8)
    assert q["wagon_wheels"].tolist() == [0]
    assert q["degenerate_edges"].tolist() == [[1, 2]]
    assert q["degenerate_faces"].tolist() == [0]


def test_topology_summary_torus_and_open_patch(torus):
    t = pygamer.topology_summary(torus)
    assert t["betti"] == [1, 2, 1] and t["genus"] == 1 and t["solid"]
    V, F = cube_arrays()
    open_box = pygamer.SurfaceMesh.from_arrays(V, F[2:])  # bottom removed: a disc
    t = pygamer.topology_summary(open_box)
    assert t["boundary_loops"] == 1 and t["genus"] == 0 and t["betti"] == [1, 0, 0]
    assert not t["solid"]
    assert sorted(map(sorted, t["boundary_edges"].tolist())) == [[0, 1], [0, 2], [1, 3], [2, 3]]


def test_self_intersections_two_crossing_cubes():
    V, F = cube_arrays()
    V2 = np.vstack([V, V + 0.5])
    F2 = np.vstack([F, F + 8])
    pairs = pygamer.self_intersections(pygamer.SurfaceMesh.from_arrays(V2, F2))
    assert pairs.shape[1] == 2 and len(pairs) > 0
    assert (pairs[:, 0] < 12).all() and (pairs[:, 1] >= 12).all()
    assert len(pygamer.self_intersections(pygamer.SurfaceMesh.from_arrays(V, F))) == 0


def test_curvature_torus_outer_equator_both_methods(torus):
    V = torus.vertices
    outer = np.flatnonzero((np.abs(V[:, 2]) < 1e-9) & (np.hypot(V[:, 0], V[:, 1]) > 1.4))
    assert len(outer) == 120
    R, r = 1.0, 0.5
    for method in ("mdsb", "jet"):
        c = pygamer.curvature(torus, method=method)
        assert c["mean"][outer] == pytest.approx((R + 2 * r) / (2 * r * (R + r)), rel=0.05)
        assert c["gaussian"][outer] == pytest.approx(1 / (r * (R + r)), rel=0.05)
        assert np.all(c["k1"] >= c["k2"])
        assert np.allclose(c["deviatoric"], 0.5 * (c["k1"] - c["k2"]))
    assert "direction1" in pygamer.curvature(torus, method="jet")
    with pytest.raises(ValueError, match="method"):
        pygamer.curvature(torus, method="cubic")
    with pytest.raises(ValueError, match=r"^curvature: jet_degree must be 2, 3 or 4 \(got 7\)$"):
        pygamer.curvature(torus, method="jet", jet_degree=7)


def test_surface_distance_offset_planes():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)
    F = np.array([[0, 1, 3], [0, 3, 2]])
    a = pygamer.SurfaceMesh.from_arrays(V, F)
    b = pygamer.SurfaceMesh.from_arrays(V + [0, 0, 0.1], F)
    d = pygamer.surface_distance(a, b)
    assert d["hausdorff"] == pytest.approx(0.1) and d["rms"] == pytest.approx(0.1)
    assert d["relative_hausdorff"] == pytest.approx(0.1 / np.sqrt(2 + 0.01))
    with pytest.raises(ValueError, match="face_sample_order"):
        pygamer.surface_distance(a, b, face_samples=3)
