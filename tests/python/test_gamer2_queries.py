"""GAMer 2's per-simplex questions in pygamer's layer (getNormal, onBoundary, getName, getCover), each
checked against an independent fact of the mesh: the border of a grid, the radial direction of a
sphere, twice a face's area."""
import numpy as np
import pytest

import pygamer


def grid(n=3):
    """An open n x n grid of unit squares in z = 0, two triangles per square wound towards +z."""
    xs, ys = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="xy")
    V = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)]).astype(float)
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    F = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return pygamer.gamer2.SurfaceMesh(pygamer.SurfaceMesh.from_arrays(V, F)), V, n


def test_on_boundary_is_the_border_of_a_grid():
    mesh, V, n = grid()
    on_border = (V[:, 0] % n == 0) | (V[:, 1] % n == 0)
    assert [mesh.onBoundary(v) for v in mesh.vertexIDs] == on_border.tolist()

    def along_border(keys):
        p, q = V[list(keys)]
        return any(p[k] == q[k] and p[k] % n == 0 for k in (0, 1))
    assert [mesh.onBoundary(e) for e in mesh.edgeIDs] == [along_border(e.indices()) for e in mesh.edgeIDs]
    faces = [f.indices() for f in mesh.faceIDs]
    expected = [any(along_border(pair) for pair in ((a, b), (b, c), (a, c))) for a, b, c in faces]
    assert [mesh.onBoundary(f) for f in mesh.faceIDs] == expected and 0 < sum(expected) < len(faces)
    closed = pygamer.surfacemesh.sphere(2)
    assert not any(closed.onBoundary(s) for ids in (closed.vertexIDs, closed.edgeIDs, closed.faceIDs) for s in ids)


def test_normals_point_out_of_a_sphere_and_measure_twice_the_area():
    sphere = pygamer.surfacemesh.sphere(3)
    V, _, F = sphere.to_ndarray()
    for f in list(sphere.faceIDs)[:50]:
        a, b, c = V[sorted(f.indices())]
        n = sphere.getNormal(f)
        assert np.linalg.norm(n) == pytest.approx(np.linalg.norm(np.cross(b - a, c - a)), rel=1e-12)  # 2 x area
        assert n @ (a + b + c) > 0                                  # outward
    for v in list(sphere.vertexIDs)[:50]:
        n = sphere.getNormal(v)
        p = v.data().position
        assert n @ p / np.linalg.norm(n) / np.linalg.norm(p) > np.cos(np.radians(3))   # about radial


def test_a_normal_follows_a_position_written_through_a_handle():
    mesh, _, _ = grid()
    face = next(iter(mesh.faceIDs))
    before = mesh.getNormal(face).copy()
    np.testing.assert_allclose(before, [0, 0, 1])              # a unit right triangle, towards +z
    key = face.indices()[0]
    mesh.getVertex([key]).data().position = [0, 0, 1]            # lift a corner
    assert not np.allclose(mesh.getNormal(face), before)


def test_names_and_covers():
    mesh, _, n = grid()
    v = mesh.getVertex([n + 2])                                  # an inner vertex: 6 neighbours
    assert mesh.getName(v) == [n + 2] and mesh.getCover(v) == v.cover() and len(mesh.getCover(v)) == 6
    faces = {tuple(sorted(f.indices())) for f in mesh.faceIDs}
    for e in mesh.edgeIDs:
        a, b = mesh.getName(e)
        cover = mesh.getCover(e)
        assert len(cover) == (1 if mesh.onBoundary(e) else 2)
        assert all(tuple(sorted((a, b, c))) in faces for c in cover)
    f = next(iter(mesh.faceIDs))
    assert mesh.getName(f) == f.indices()


def test_wrong_kinds_are_type_errors():
    mesh, _, _ = grid()
    edge = next(iter(mesh.edgeIDs))
    with pytest.raises(TypeError, match="getNormal: expected a VertexID or FaceID of this mesh, got EdgeID"):
        mesh.getNormal(edge)
    with pytest.raises(TypeError, match="getCover: expected a VertexID or EdgeID of this mesh, got FaceID"):
        mesh.getCover(next(iter(mesh.faceIDs)))
    with pytest.raises(TypeError, match="onBoundary: expected"):
        mesh.onBoundary([0])
