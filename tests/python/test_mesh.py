"""pygamer.SurfaceMesh / TetMesh: array round trips, topology queries, validation messages."""
import copy

import numpy as np
import pytest

import pygamer


def signed_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def test_round_trip_is_exact(tetrahedron):
    V, F = tetrahedron
    V = V + np.array([1e-17, np.pi, -1 / 3])
    m = pygamer.SurfaceMesh.from_arrays(V, F, markers=[4, 0, -2, 7])
    assert np.array_equal(m.vertices, V)
    assert np.array_equal(m.faces, F)
    assert m.faces.dtype == np.int32 and m.vertices.dtype == np.float64
    assert m.markers.tolist() == [4, 0, -2, 7]
    assert (m.n_vertices, m.n_edges, m.n_faces) == (4, 6, 4)
    assert signed_volume(m.vertices, m.faces) > 0
    m.validate()


def test_topology_of_a_closed_tetrahedron(tetrahedron):
    t = pygamer.SurfaceMesh.from_arrays(*tetrahedron).topology()
    assert t["closed"] and t["manifold"] and t["orientable"] and t["consistently_oriented"]
    assert t["euler_characteristic"] == 2 and t["components"] == 1
    assert t["boundary_edges"].shape == (0, 2)


def test_topology_finds_each_defect(tetrahedron):
    V, F = tetrahedron
    # Remove a face (3 boundary edges), flip another (inconsistent edges), add a bow-tie fan.
    V2 = np.vstack([V, [[-1, 0, 0], [-1, -1, 0]]])
    F2 = np.vstack([F[:2], F[2][::-1], [[0, 4, 5]]])
    t = pygamer.SurfaceMesh.from_arrays(V2, F2).topology()
    assert not t["closed"]
    assert t["nonmanifold_vertices"].tolist() == [0]
    assert not t["manifold"]
    assert not t["consistently_oriented"]
    boundary = {tuple(sorted(e)) for e in t["boundary_edges"].tolist()}
    assert {(4, 5), (0, 4), (0, 5)} <= boundary
    assert t["components"] == 1


def test_duplicate_faces_are_reported(tetrahedron):
    V, F = tetrahedron
    F2 = np.vstack([F, F[1][::-1]])
    m, report = pygamer.SurfaceMesh.from_arrays(V, F2, return_report=True)
    assert m.n_faces == 4
    assert report["duplicate_faces_dropped"] == 1
    assert report["dropped_faces"].tolist() == [4] and report["duplicate_of"].tolist() == [1]


@pytest.mark.parametrize("V, F, markers, message", [
    (np.zeros((4, 2)), [[0, 1, 2]], None, r"V must have shape \(n, 3\)"),
    (np.array([["a", "b", "c"]] * 3), [[0, 1, 2]], None, "must hold real numbers"),
    (np.array([[0, 0, 0], [1, 0, np.inf], [0, 1, 0]]), [[0, 1, 2]], None, "V row 1 is not finite"),
    (np.eye(3), [[0, 1]], None, r"F must have shape \(m, 3\)"),
    (np.eye(3), [[0.0, 1.0, 2.0]], None, "F must be an integer array"),
    (np.eye(3), [[0, 1, 3]], None, "F row 0 .*refers to vertex 3"),
    (np.eye(3), [[0, 1, -1]], None, "refers to vertex -1"),
    (np.eye(3), [[0, 1, 2], [1, 1, 2]], None, r"F row 1 \(face 1\) repeats a vertex"),
    (np.eye(3), [[0, 1, 2]], [1, 2], r"markers must have shape \(1,\)"),
    (np.eye(3), [[0, 1, 2]], [1.5], "markers must be an integer array"),
    (np.eye(3), [[0, 1, 2]], [2**40], "32-bit"),
])
def test_bad_arrays_raise_value_error_saying_what_to_fix(V, F, markers, message):
    with pytest.raises(ValueError, match=message):
        pygamer.SurfaceMesh.from_arrays(V, F, markers)


def test_core_still_checks_direct_calls():
    with pytest.raises(pygamer.MeshError, match="simplex 0 .*out of range"):
        pygamer.SurfaceMesh._from_arrays(np.eye(3), np.array([[0, 1, 5]]), None)


def test_set_vertices_and_markers_and_copy(tetrahedron):
    m = pygamer.SurfaceMesh.from_arrays(*tetrahedron)
    c = copy.copy(m)
    m.set_vertices(m.vertices * 2)
    m.set_markers([1, 2, 3, 4])
    assert c.vertices.max() == 1 and m.vertices.max() == 2
    assert c.markers.tolist() == [0, 0, 0, 0]
    with pytest.raises(ValueError, match=r"shape \(4, 3\)"):
        m.set_vertices(np.zeros((3, 3)))
    with pytest.raises(ValueError):
        m.set_markers([1])


def test_orient_repairs_flipped_faces(tetrahedron):
    V, F = tetrahedron
    F = F.copy()
    F[1] = F[1][::-1]
    m = pygamer.SurfaceMesh.from_arrays(V, F)
    assert m.orientation()["inconsistent_edges"] == 3
    r = m.orient()
    assert r["flipped"] in (1, 3)  # the seed face keeps its orientation
    assert m.orientation()["inconsistent_edges"] == 0


def test_domain_settings(tetrahedron):
    m = pygamer.SurfaceMesh.from_arrays(*tetrahedron)
    assert (m.domain_marker, m.is_hole, m.max_volume, m.region_point) == (1, False, None, None)
    m.domain_marker, m.is_hole, m.max_volume, m.region_point = 7, True, 0.5, (0.1, 0.1, 0.1)
    assert (m.domain_marker, m.is_hole, m.max_volume, tuple(m.region_point)) == (7, True, 0.5, (0.1, 0.1, 0.1))


def test_tet_mesh_round_trip_and_validation():
    V = np.array([[i & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], dtype=float)
    T = np.array([[0, 1, 3, 7], [0, 3, 2, 7], [0, 2, 6, 7], [0, 6, 4, 7], [0, 4, 5, 7], [0, 5, 1, 7]])
    t = pygamer.TetMesh.from_arrays(V, T, cell_markers=np.arange(6), faces=[[0, 1, 3]], face_markers=[9])
    assert (t.n_vertices, t.n_cells, t.n_boundary_faces) == (8, 6, 12)
    assert np.array_equal(t.cells, T) and t.cell_markers.tolist() == list(range(6))
    assert t.faces.tolist() == [[0, 1, 3]] and t.face_markers.tolist() == [9]
    assert t.euler_characteristic == 1
    with pytest.raises(ValueError, match="T row 0 .*cell 0"):
        pygamer.TetMesh.from_arrays(V, [[0, 1, 3, 8]])
    with pytest.raises(pygamer.MeshError, match="not a face of any tetrahedron"):
        pygamer.TetMesh.from_arrays(V, T, faces=[[0, 1, 6]], face_markers=[1])
