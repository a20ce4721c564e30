"""pygamer.tetrahedralize(size_field=...): tetrahedra that grow with the distance from the marked faces
(TetGen -m on a background mesh, docs/tetrahedralization.md "Size field").

The input: a sphere (radius 1, 320 faces, marked 5) as a hole in a box of side 9 around it. Expected
figures come from the geometry (distances from the sphere, the sphere's own edge lengths), not from
the code under test."""
import numpy as np
import pytest

import pygamer
from tet_meshes import icosphere

SPHERE_MARKER = 5


def edge_lengths(V, F):
    return np.linalg.norm(V[F[:, [1, 2, 0]]] - V[F], axis=2)


@pytest.fixture(scope="module")
def sphere():
    d = icosphere((0, 0, 0), 1.0, 2, SPHERE_MARKER)
    s = pygamer.SurfaceMesh.from_arrays(d["V"], d["F"], d["markers"])
    s.is_hole = True
    return s


def with_box(sphere, box_marker=0, box_edge=2.0):
    box = pygamer.enclosing_box([sphere], margin=3.5, relative=False, marker=box_marker, edge_length=box_edge)
    box.domain_marker = 1
    return [box, sphere]


def cell_figures(mesh):
    """(distance of each cell's centroid from the sphere, mean edge length of each cell)."""
    P = mesh.vertices[mesh.cells]
    distance = np.linalg.norm(P.mean(axis=1), axis=1) - 1.0
    pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    edges = np.stack([np.linalg.norm(P[:, a] - P[:, b], axis=1) for a, b in pairs], axis=1)
    return distance, edges.mean(axis=1)


def test_cells_grow_with_the_distance_at_the_gradation(sphere):
    h0 = edge_lengths(sphere.vertices, sphere.faces).mean()
    mesh, stats = pygamer.tetrahedralize(with_box(sphere), size_field={"gradation": 1.3})
    assert "m" in stats["switches"]
    distance, size = cell_figures(mesh)
    near = size[distance < h0].mean()
    # Next to the sphere the cells have about its edge length (TetGen keeps the surface, Y).
    assert 0.6 * h0 < near < 1.6 * h0
    # Farther out they grow, and no faster than the gradation allows: (g - 1) = 0.3 per unit distance.
    previous = near
    for lo, hi in ((0.5, 1.0), (1.0, 2.0), (2.0, 3.0)):
        ring = size[(distance >= lo) & (distance < hi)].mean()
        assert previous < ring < 1.6 * (h0 + 0.3 * hi), (lo, hi)
        previous = ring
    assert previous > 2 * near


def test_a_larger_gradation_gives_fewer_cells(sphere):
    counts = [pygamer.tetrahedralize(with_box(sphere), size_field={"gradation": g})[0].n_cells
              for g in (1.2, 1.3, 1.5)]
    assert counts[0] > 1.3 * counts[1] > 1.3 * 1.3 * counts[2]


def graded(sphere, **field):
    """(cell count, distance of each cell from the sphere, mean edge of each cell) with this size field."""
    mesh, _ = pygamer.tetrahedralize(with_box(sphere), size_field=field)
    return (mesh.n_cells, *cell_figures(mesh))


def test_max_size_caps_the_far_cells(sphere):
    n_free, d_free, s_free = graded(sphere, gradation=1.5)
    n_capped, d_capped, s_capped = graded(sphere, gradation=1.5, max_size=0.8)
    assert n_capped > 1.5 * n_free
    # Free growth reaches 0.3 + 0.5 * 2 = 1.3 at distance 2; the cap holds the mean edge near 0.8.
    assert s_free[d_free > 2.0].mean() > 1.1
    assert s_capped[d_capped > 2.0].mean() < 0.8 * 1.25


def test_a_given_surface_size_refines_near_the_surface(sphere):
    n_local, d_local, s_local = graded(sphere, gradation=1.3)
    n_fine, d_fine, s_fine = graded(sphere, gradation=1.3, surface_size=0.15)
    assert n_fine > 1.5 * n_local
    in_ring = (0.3, 0.6)
    assert (s_fine[(d_fine > in_ring[0]) & (d_fine < in_ring[1])].mean()
            < 0.9 * s_local[(d_local > in_ring[0]) & (d_local < in_ring[1])].mean())


def test_only_the_marked_faces_are_sources(sphere):
    # A fine box (edges 0.3): marked, it is a source too and refines the cells near it.
    unmarked, _ = pygamer.tetrahedralize(with_box(sphere, 0, 0.3), size_field={"gradation": 1.3})
    marked, _ = pygamer.tetrahedralize(with_box(sphere, 10, 0.3), size_field={"gradation": 1.3})
    assert marked.n_cells > 1.5 * unmarked.n_cells

    def all_marked_as(m):
        domains = with_box(sphere, 10, 0.3)
        for d in domains:
            d.set_markers(np.full(d.n_faces, m, dtype=np.int32))
        return pygamer.tetrahedralize(domains, size_field={"gradation": 1.3})[0].cells
    # With no face marked at all, every face is a source: the mesh of every face marked.
    assert np.array_equal(all_marked_as(0), all_marked_as(7))
    assert np.array_equal(all_marked_as(7), marked.cells)


@pytest.mark.parametrize("field, message", [
    ({"gradation": 0.5}, r"size_field.gradation must be a number >= 1, got 0.5"),
    ({"gradation": float("nan")}, r"size_field.gradation must be a number >= 1, got nan"),
    ({"surface_size": -1.0}, r"size_field.surface_size must be > 0, got -1"),
    ({"max_size": 0.0}, r"size_field.max_size must be > 0, got 0"),
    ({"surface_size": 2.0, "max_size": 1.0}, r"size_field.max_size \(1\) must be >= size_field.surface_size \(2\)"),
    ({"gradient": 1.2}, r"tetrahedralize size_field: unknown option 'gradient'"),
    ({"gradation": "fast"}, r"option 'gradation' must be a number, got 'fast'"),
])
def test_bad_size_fields_are_value_errors_naming_the_field(sphere, field, message):
    with pytest.raises(ValueError, match=message):
        pygamer.tetrahedralize(with_box(sphere), size_field=field)


def test_a_size_field_needs_quality_refinement(sphere):
    with pytest.raises(ValueError, match=r"size_field needs quality=True"):
        pygamer.tetrahedralize(with_box(sphere), size_field={}, quality=False)
    with pytest.raises(ValueError, match=r"option 'size_field' must be a dict of gradation, max_size, "
                                         r"surface_size, or None, got 3"):
        pygamer.tetrahedralize(with_box(sphere), size_field=3)
