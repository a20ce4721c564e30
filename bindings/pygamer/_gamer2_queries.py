"""GAMer 2's questions about one simplex of a SurfaceMesh: getNormal, onBoundary, getName and getCover
(a mixin of pygamer.gamer2.SurfaceMesh). Answers come from the mesh's current arrays, positions
written through handles included; the connectivity they need is computed once per change of the faces.
"""
import numpy as np

from ._gamer2_simplices import EdgeID, FaceID, VertexID


def _kind_error(call, simplex, kinds):
    return TypeError(f"{call}: expected a {' or '.join(kinds)} of this mesh, got {type(simplex).__name__}")


class SimplexQueries:
    def _incident_faces(self, row):
        """Rows of the faces around vertex `row` (a CSR of the faces, sorted by vertex, made once)."""
        if self._vfaces is None:
            flat = self._faces().astype(np.int64).ravel()
            order = np.argsort(flat, kind="stable")
            self._vfaces = (order // 3, np.searchsorted(flat[order], np.arange(self._m.n_vertices + 1)))
        faces, starts = self._vfaces
        return faces[starts[row]:starts[row + 1]]

    def _face_normals(self, rows):
        V, F = self._positions(), self._faces()[rows]
        a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
        return np.cross(b - a, c - a)

    def getNormal(self, simplex):
        """GAMer 2's normal (3,) of a face or a vertex, as a numpy array. A face's: the cross product of
        its edges in its winding, so outward on a surface wound outward, of length twice its area. A
        vertex's: the mean of the normals of its faces (not of unit length; (0, 0, 0) on no face)."""
        if isinstance(simplex, FaceID):
            return self._face_normals([simplex._row()])[0]
        if isinstance(simplex, VertexID):
            rows = self._incident_faces(simplex._row())
            return self._face_normals(rows).mean(axis=0) if rows.size else np.zeros(3)
        raise _kind_error("getNormal", simplex, ("VertexID", "FaceID"))

    def _boundary(self):
        """(edge on the boundary (nEdges,), vertex on the boundary (nVertices,)): an edge of one face."""
        if self._bd is None:
            on_edge = self._edge_faces() == 1
            on_vertex = np.zeros(self._m.n_vertices, dtype=bool)
            on_vertex[self._edges()[on_edge].ravel()] = True
            self._bd = (on_edge, on_vertex)
        return self._bd

    def onBoundary(self, simplex):
        """True for an edge of one face only, a vertex of such an edge, and a face with such an edge."""
        on_edge, on_vertex = self._boundary()
        if isinstance(simplex, VertexID):
            return bool(on_vertex[simplex._row()])
        if isinstance(simplex, EdgeID):
            return bool(on_edge[simplex._row()])
        if isinstance(simplex, FaceID):
            a, b, c = simplex.indices()
            return any(on_edge[self.getEdge(pair)._row()] for pair in ((a, b), (b, c), (a, c)))
        raise _kind_error("onBoundary", simplex, ("VertexID", "EdgeID", "FaceID"))

    def getName(self, simplex):
        """The vertex keys of a simplex, ascending (its indices())."""
        if isinstance(simplex, (VertexID, EdgeID, FaceID)):
            return simplex.indices()
        raise _kind_error("getName", simplex, ("VertexID", "EdgeID", "FaceID"))

    def getCover(self, simplex):
        """Keys that each make a simplex one dimension up: a vertex's neighbours, an edge's opposite
        vertices (one per face on the edge), ascending."""
        if isinstance(simplex, VertexID):
            return simplex.cover()
        if isinstance(simplex, EdgeID):
            a, b = simplex.indices()
            rows = np.intersect1d(self._incident_faces(a), self._incident_faces(b))
            return sorted(int(v) for f in self._faces()[rows].tolist() for v in f if v not in (a, b))
        raise _kind_error("getCover", simplex, ("VertexID", "EdgeID"))
