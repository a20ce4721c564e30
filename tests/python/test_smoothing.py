"""pygamer conditioning: smooth_surface, flip_edges, normal_smooth, refine, transforms, orient_outward,
split_components; their argument checks and error paths."""
import math

import numpy as np
import pytest

import pygamer

PHI = (1 + 5 ** 0.5) / 2
ICO_V = np.array([[-1, PHI, 0], [1, PHI, 0], [-1, -PHI, 0], [1, -PHI, 0], [0, -1, PHI], [0, 1, PHI],
                  [0, -1, -PHI], [0, 1, -PHI], [PHI, 0, -1], [PHI, 0, 1], [-PHI, 0, -1], [-PHI, 0, 1]], float)
ICO_F = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
                  [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
                  [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]])


def volume(mesh):
    V, F = mesh.vertices, mesh.faces
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)


def min_angle(mesh):
    V, F = mesh.vertices, mesh.faces
    out = 180.0
    for i in range(3):
        a, b, c = V[F[:, i]], V[F[:, (i + 1) % 3]], V[F[:, (i + 2) % 3]]
        u, w = b - a, c - a
        ang = np.degrees(np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), np.einsum("ij,ij->i", u, w)))
        out = min(out, float(ang.min()))
    return out


def sphere(level, noise=0.0, seed=0):
    """Unit icosphere built with pygamer.refine and projection; optional radial noise."""
    m = pygamer.SurfaceMesh.from_arrays(ICO_V / np.linalg.norm(ICO_V[0]), ICO_F)
    for _ in range(level):
        pygamer.refine(m)
        V = m.vertices
        m.set_vertices(V / np.linalg.norm(V, axis=1)[:, None])
    if noise:
        V = m.vertices
        r = 1 + noise * np.random.default_rng(seed).uniform(-1, 1, len(V))
        m.set_vertices(V * r[:, None])
    return m


def test_defaults_live_in_cpp_and_are_documented():
    o = pygamer.SmoothOptions()
    assert (o.iterations, o.rings, o.preserve_ridges, o.ridge_angle, o.flip_edges) == (6, 2, False, 60.0, True)
    assert pygamer.NormalSmoothOptions().anisotropy == 1.0
    assert "iterations=6" in pygamer.smooth_surface.__doc__
    assert "ridge_angle=60.0" in pygamer.smooth_surface.__doc__
    assert "anisotropy=1.0" in pygamer.normal_smooth.__doc__


def test_smooth_surface_noisy_sphere():
    m = sphere(4, noise=0.01, seed=1)
    dev0 = np.abs(np.linalg.norm(m.vertices, axis=1) - 1).max()
    a0 = min_angle(m)
    n_v, n_f = m.n_vertices, m.n_faces
    stats = pygamer.smooth_surface(m, iterations=10)
    m.validate()
    assert (m.n_vertices, m.n_faces) == (n_v, n_f)
    assert stats["iterations"] == 10
    assert stats["min_angle_before"] == pytest.approx(a0, abs=1e-9)
    assert stats["min_angle_after"] == pytest.approx(min_angle(m), abs=1e-9)
    assert stats["min_angle_after"] > max(25.0, a0)
    assert abs(volume(m) / (4 / 3 * math.pi) - 1) < 0.005
    assert np.abs(np.linalg.norm(m.vertices, axis=1) - 1).max() < dev0
    assert len(stats["flips_per_iteration"]) == 10 and sum(stats["flips_per_iteration"]) == stats["flips"]
    assert m.topology()["consistently_oriented"]


def test_smooth_surface_options_and_errors():
    m = sphere(2, noise=0.02)
    V0 = m.vertices
    with pytest.raises(ValueError, match=r"^smooth_surface: unknown option 'iteratons' \(valid: cap_flips, "):
        pygamer.smooth_surface(m, iteratons=3)
    with pytest.raises(ValueError, match="rings"):
        pygamer.smooth_surface(m, rings=7)
    with pytest.raises(ValueError, match="ridge_angle"):
        pygamer.smooth_surface(m, ridge_angle=200.0)
    with pytest.raises(ValueError, match="valence_weight"):
        pygamer.smooth_surface(m, flip={"valence_weight": -1.0})
    with pytest.raises(ValueError, match="^smooth_surface: option 'iterations' must be an integer, got 'many'$"):
        pygamer.smooth_surface(m, iterations="many")
    for inside_flip in ({"preserve_ridges": True}, {"ridge_angle": 30.0, "preserve_ridges": False}):
        with pytest.raises(ValueError, match="^smooth_surface: set (preserve_ridges|preserve_ridges and "
                                             "ridge_angle) on smooth_surface itself, not inside flip"):
            pygamer.smooth_surface(m, flip=inside_flip)
    with pytest.raises(ValueError, match=r"^smooth_surface: iterations must be >= 0, got -1$"):
        pygamer.smooth_surface(m, iterations=-1)
    with pytest.raises(TypeError, match="SurfaceMesh"):
        pygamer.smooth_surface(V0)
    with pytest.raises(TypeError, match="progress"):
        pygamer.smooth_surface(m, progress=3)
    np.testing.assert_array_equal(m.vertices, V0)
    # A flip sub-option and zero iterations are accepted.
    assert pygamer.smooth_surface(m, iterations=0, flip={"valence_weight": 1.0})["iterations"] == 0
    np.testing.assert_array_equal(m.vertices, V0)


def test_mask_keeps_unselected_vertices_bit_for_bit():
    m = sphere(3, noise=0.02, seed=2)
    V0 = m.vertices
    mask = V0[:, 2] > 0
    stats = pygamer.smooth_surface(m, mask=mask)
    V1 = m.vertices
    np.testing.assert_array_equal(V1[~mask], V0[~mask])
    moved = (V1 != V0).any(axis=1)
    assert moved[mask].sum() == stats["vertices_moved"] > 0
    with pytest.raises(ValueError, match="shape"):
        pygamer.smooth_surface(m, mask=mask[:-1])
    with pytest.raises(ValueError, match="bool"):
        pygamer.smooth_surface(m, mask=mask.astype(int))
    m2 = sphere(3, noise=0.02, seed=2)
    s2 = pygamer.normal_smooth(m2, mask=mask)
    np.testing.assert_array_equal(m2.vertices[~mask], V0[~mask])
    assert s2["vertices_moved"] > 0


def test_progress_and_cancellation():
    m = sphere(3, noise=0.02, seed=3)
    V0, F0 = m.vertices, m.faces
    seen = []
    pygamer.smooth_surface(m, iterations=4, progress=lambda f, msg: seen.append((f, msg)))
    assert [f for f, _ in seen] == [0.25, 0.5, 0.75, 1.0]
    assert "iteration 4 of 4" in seen[-1][1]
    m = sphere(3, noise=0.02, seed=3)
    with pytest.raises(pygamer.Cancelled):
        pygamer.smooth_surface(m, iterations=4, progress=lambda f, msg: f < 0.5)
    np.testing.assert_array_equal(m.vertices, V0)
    np.testing.assert_array_equal(m.faces, F0)

    def boom(f, msg):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        pygamer.normal_smooth(m, iterations=2, progress=boom)
    np.testing.assert_array_equal(m.vertices, V0)
    m.validate()


def test_flip_edges_rhombus():
    V = np.array([[-1, 0, 0], [1, 0, 0], [0, 0.5, 0], [0, -0.5, 0]], float)
    m = pygamer.SurfaceMesh.from_arrays(V, [[0, 1, 2], [1, 0, 3]], markers=[4, 4])
    stats = pygamer.flip_edges(m)
    assert stats["flipped"] == 1
    assert sorted(map(sorted, m.faces.tolist())) == [[0, 2, 3], [1, 2, 3]]
    assert m.markers.tolist() == [4, 4]
    assert min_angle(m) == pytest.approx(2 * math.degrees(math.atan(0.5)))
    roof = pygamer.SurfaceMesh.from_arrays([[-1, 0, 0], [1, 0, 0], [0, .5, -.5], [0, -.5, -.5]], [[0, 1, 2], [1, 0, 3]])
    assert pygamer.flip_edges(roof.copy(), preserve_ridges=True)["rejected_ridge"] == 1
    assert pygamer.flip_edges(roof.copy(), preserve_ridges=True, ridge_angle=91.0)["flipped"] == 1
    with pytest.raises(ValueError, match="keep_min_angle"):
        pygamer.flip_edges(m, keep_min_angle=90.0)


def test_normal_smooth():
    m = sphere(4, noise=0.01, seed=4)
    rms0 = np.sqrt(np.mean((np.linalg.norm(m.vertices, axis=1) - 1) ** 2))
    stats = pygamer.normal_smooth(m, anisotropy=1.0)
    m.validate()
    rms1 = np.sqrt(np.mean((np.linalg.norm(m.vertices, axis=1) - 1) ** 2))
    assert rms1 < 0.8 * rms0
    assert stats["iterations"] == 1 and stats["vertices_moved"] > 0.5 * m.n_vertices
    assert stats["min_angle_after"] >= stats["min_angle_before"]
    assert abs(volume(m) / (4 / 3 * math.pi) - 1) < 0.005
    with pytest.raises(ValueError, match="anisotropy"):
        pygamer.normal_smooth(m, anisotropy=-2.0)


def test_refine_counts_markers_and_mask():
    m = sphere(1)
    markers = np.arange(m.n_faces, dtype=np.int32) % 3 + 1
    m.set_markers(markers)
    v, e, f = m.n_vertices, m.n_edges, m.n_faces
    vol = volume(m)
    stats = pygamer.refine(m)
    assert (m.n_vertices, m.n_faces) == (v + e, 4 * f)
    assert stats["faces_split"] == f and stats["faces_after"] == 4 * f
    assert np.bincount(m.markers).tolist() == (4 * np.bincount(markers)).tolist()
    assert volume(m) == pytest.approx(vol, abs=1e-12)
    mask = m.vertices[:, 0] > 0.5
    stats = pygamer.refine(m, mask=mask)
    m.validate()
    assert m.topology()["closed"] and stats["faces_closed"] > 0
    with pytest.raises(ValueError, match="shape"):
        pygamer.refine(m, mask=np.ones(3, bool))


def test_transforms():
    m = sphere(2)
    V0 = m.vertices
    pygamer.translate(m, [1, 2, 3])
    np.testing.assert_allclose(m.vertices, V0 + [1, 2, 3], atol=1e-15)
    c, r = pygamer.center_radius(m)
    np.testing.assert_allclose(c, [1, 2, 3], atol=1e-12)
    assert r == pytest.approx(1.0)
    np.testing.assert_allclose(pygamer.centre(m), [-1, -2, -3], atol=1e-12)
    vol = volume(m)
    pygamer.scale(m, 2.0)
    assert volume(m) == pytest.approx(8 * vol)
    pygamer.scale(m, [-1, 1, 1])
    assert volume(m) == pytest.approx(8 * vol)  # mirrored, winding fixed
    M = np.eye(4)
    M[:3, 3] = [5, 0, 0]
    M[0, 0] = 0.5
    pygamer.transform(m, M)
    assert volume(m) == pytest.approx(4 * vol)
    assert m.vertices[:, 0].mean() == pytest.approx(5.0, abs=1e-9)
    before = m.vertices
    with pytest.raises(ValueError, match="shape"):
        pygamer.transform(m, np.eye(3))
    with pytest.raises(ValueError, match="finite"):
        pygamer.translate(m, [0, np.nan, 0])
    with pytest.raises(ValueError, match="0"):
        pygamer.scale(m, [1, 0, 1])
    with pytest.raises(pygamer.MeshError, match="singular"):
        pygamer.transform(m, np.diag([1.0, 1.0, 0.0, 1.0]))
    np.testing.assert_array_equal(m.vertices, before)


def test_orient_outward_and_split_components():
    a = sphere(2)
    b = sphere(1)
    Va, Fa = a.vertices, a.faces[:, ::-1]  # inside out
    Vb, Fb = b.vertices * 0.5 + [3, 0, 0], b.faces
    m = pygamer.SurfaceMesh.from_arrays(np.vstack([Vb, Va]), np.vstack([Fb, Fa + len(Vb)]),
                                        markers=np.r_[np.full(len(Fb), 2), np.full(len(Fa), 5)])
    assert volume(m) < 0
    stats = pygamer.orient_outward(m)
    assert stats["components"] == 2 and stats["closed_components"] == 2 and stats["components_turned"] == 1
    pieces = pygamer.split_components(m)
    assert [p.n_faces for p in pieces] == [len(Fa), len(Fb)]  # largest first
    assert all(isinstance(p, pygamer.SurfaceMesh) for p in pieces)
    assert set(pieces[0].markers.tolist()) == {5} and set(pieces[1].markers.tolist()) == {2}
    assert all(volume(p) > 0 for p in pieces)
    assert pieces[0].n_vertices == len(Va)
