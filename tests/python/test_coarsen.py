"""pygamer.coarsen_dense / coarsen_flat / coarsen / fill_holes: results, stats, masks, errors."""
import numpy as np
import pytest

import pygamer
import tet_meshes


def icosphere(level):
    """Unit icosphere, every vertex on the sphere (numpy, independent of C++): V, F."""
    sphere = tet_meshes.icosphere((0.0, 0.0, 0.0), 1.0, level)
    return sphere["V"], sphere["F"]


def volume(mesh):
    V, F = mesh.vertices, mesh.faces
    return float(np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6)


@pytest.fixture
def sphere():
    V, F = icosphere(4)
    rng = np.random.default_rng(0)
    V = V * (1 + 0.002 * rng.standard_normal((len(V), 1)))
    return pygamer.SurfaceMesh.from_arrays(V, F)


def test_coarsen_dense_defaults_come_from_cpp():
    o = pygamer._core.CoarsenDenseOptions()
    assert (o.rate, o.weight, o.iterations) == (1.6, 10.0, 1)
    f = pygamer._core.CoarsenFlatOptions()
    assert (f.rate, f.weight, f.rings) == (0.016, 0.5, 2)
    h = pygamer._core.FillHolesOptions()
    assert (h.max_hole_edges, h.marker, h.refine) == (1000, 0, True)


def test_coarsen_dense_reduces_and_reports(sphere):
    v0 = volume(sphere)
    s = pygamer.coarsen_dense(sphere, rate=1e6, iterations=2)
    sphere.validate()
    assert s["vertices_before"] == 2562 and s["vertices_after"] == sphere.n_vertices
    assert sum(s["removed_per_pass"]) == s["vertices_before"] - s["vertices_after"] > 500
    t = sphere.topology()
    assert t["closed"] and t["manifold"] and t["consistently_oriented"] and t["euler_characteristic"] == 2
    assert abs(volume(sphere) / v0 - 1) < 0.02
    assert s["kept"].dtype == np.int32 and s["kept"].shape == s["kept_reasons"].shape
    assert set(s["kept_reasons"].tolist()) <= set(pygamer.KEEP_REASONS)
    assert s["min_angle_after_deg"] > 0


def test_mask_keeps_vertices_bit_for_bit(sphere):
    V0 = sphere.vertices.copy()
    mask = np.zeros(sphere.n_vertices, bool)
    mask[V0[:, 2] > 0] = True  # only the upper half may change
    s = pygamer.coarsen_dense(sphere, rate=1e6, mask=mask)
    assert s["vertices_after"] < s["vertices_before"]
    V1 = sphere.vertices
    src = s["vertex_source"]
    assert len(src) == sphere.n_vertices and (np.diff(src) > 0).all()
    assert np.array_equal(V1[~mask[src]], V0[src][~mask[src]])  # same rows, same bits
    # Every masked vertex is still there with exactly the same coordinates.
    assert {tuple(p) for p in V0[~mask]} <= {tuple(p) for p in V1}
    assert "masked" in s["kept_reasons"].tolist()
    rows = s["kept"][s["kept_reasons"] == "masked"]
    assert (V1[rows, 2] <= 0).all()


def test_vertex_source_gives_rows_before_the_call_also_on_a_coarsened_mesh(sphere):
    # After a first coarsening the mesh's vertex handles have gaps; the second call's vertex_source
    # must still index the rows the vertices had before that call (the rows of V1), so that masked
    # vertices, which keep their coordinates bit for bit, are found at their source rows.
    pygamer.coarsen_dense(sphere, rate=1e6)
    V1 = sphere.vertices.copy()
    mask = V1[:, 2] > 0
    s = pygamer.coarsen_dense(sphere, rate=1e6, mask=mask)
    assert s["vertices_after"] < s["vertices_before"] == len(V1)
    src = s["vertex_source"]
    assert len(src) == sphere.n_vertices and src.max() < len(V1) and (np.diff(src) > 0).all()
    kept = ~mask[src]
    assert kept.sum() == (~mask).sum()  # every masked vertex survives
    assert np.array_equal(sphere.vertices[kept], V1[src[kept]])


def test_marker_interfaces_are_reported(sphere):
    F = sphere.faces
    z = sphere.vertices[F].mean(axis=1)[:, 2]
    sphere.set_markers(np.where(z > 0, 1, 2))
    s = pygamer.coarsen_dense(sphere, rate=1e6, iterations=3)
    assert "marker_interface" in s["kept_reasons"].tolist()
    assert set(np.unique(sphere.markers)) == {1, 2}


def test_coarsen_flat_on_a_flat_grid_keeps_the_boundary():
    n = 12
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    V = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    idx = lambda i, j: j * (n + 1) + i  # noqa: E731
    F = [(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)) for j in range(n) for i in range(n)]
    F += [(idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)) for j in range(n) for i in range(n)]
    mesh = pygamer.SurfaceMesh.from_arrays(V, np.array(F))
    s = pygamer.coarsen_flat(mesh, iterations=3)
    mesh.validate()
    assert s["vertices_after"] < s["vertices_before"] - 40
    Vn = mesh.vertices
    on_edge = (np.isclose(Vn[:, 0], 0) | np.isclose(Vn[:, 0], 1) | np.isclose(Vn[:, 1], 0) | np.isclose(Vn[:, 1], 1))
    assert on_edge.sum() == 4 * n  # every boundary vertex kept
    assert np.allclose(Vn[:, 2], 0)
    assert "boundary" in s["kept_reasons"].tolist()


def test_combined_coarsen_runs_and_option_errors(sphere):
    s = pygamer.coarsen(sphere, rate=2.0, dense_weight=10, flat_weight=0.5)
    assert s["vertices_after"] <= s["vertices_before"]
    with pytest.raises(ValueError, match="^coarsen: rate must be a positive number, got 0"):
        pygamer.coarsen_dense(sphere, rate=0)
    with pytest.raises(ValueError, match="^coarsen: rings must be in 1..5, got 9$"):
        pygamer.coarsen_flat(sphere, rings=9)
    with pytest.raises(ValueError, match="mask must have shape"):
        pygamer.coarsen_dense(sphere, mask=np.ones(3, bool))
    with pytest.raises(ValueError, match=r"^mask must be a bool array \(True = may change\), got dtype float64"):
        pygamer.coarsen_dense(sphere, mask=np.ones(sphere.n_vertices))
    with pytest.raises(TypeError, match="SurfaceMesh"):
        pygamer.coarsen_dense("mesh")


def test_fill_holes_gamer_case():
    V, F = icosphere(1)
    keep = ~np.isin(F, [0, 8]).any(axis=1)
    mesh = pygamer.SurfaceMesh.from_arrays(V, F[keep])  # vertices 0 and 8 now in no face
    ref = pygamer.SurfaceMesh.from_arrays(V, F[keep])
    s = pygamer.fill_holes(mesh, marker=5)
    assert s["holes_found"] == 2 and s["holes_filled"] == 2 and s["vertices_added"] == 0
    assert mesh.n_faces == ref.n_faces + 6 and mesh.n_edges == ref.n_edges + 4
    assert (mesh.markers == 5).sum() == 6
    assert mesh.topology()["closed"]  # rows 0 and 8 are isolated vertices, not holes
    assert [h["status"] for h in s["holes"]] == ["filled", "filled"]
    assert all(len(h["loop"]) == 5 for h in s["holes"])


def test_fill_holes_limit_and_errors():
    V, F = icosphere(3)
    keep = ~(V[F].mean(axis=1)[:, 2] > 0.9)
    mesh = pygamer.SurfaceMesh.from_arrays(V, F[keep])
    s = pygamer.fill_holes(mesh, max_hole_edges=3)
    assert s["holes_filled"] == 0 and s["holes"][0]["status"] == "too_large"
    assert len(s["unfilled_vertices"]) == len(s["holes"][0]["loop"]) > 3
    s = pygamer.fill_holes(mesh)
    assert s["holes_filled"] == 1 and mesh.topology()["boundary_edges"].shape == (0, 2)
    with pytest.raises(ValueError, match="max_hole_edges"):
        pygamer.fill_holes(mesh, max_hole_edges=-1)
    with pytest.raises(ValueError, match="^fill_holes: density must be a positive number, got 0"):
        pygamer.fill_holes(mesh, density=0)
