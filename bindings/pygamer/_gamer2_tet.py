"""pygamer.gamer2.TetMesh: GAMer 2's TetMesh counts and extractSurface over one of our pygamer.TetMesh."""
import numpy as np

from . import _core
from ._gamer2_surface import SurfaceMesh, count

# The faces of a positively oriented tetrahedron (v0, v1, v2, v3), each wound outward; face i is
# the one opposite corner i.
_OUTWARD_FACES = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])


def _row_keys(rows):
    """One comparable value per row of sorted vertex indices, for matching faces between arrays."""
    s = np.ascontiguousarray(np.sort(rows, axis=1), dtype=np.int64)
    return s.view(np.dtype((np.void, s.dtype.itemsize * 3))).ravel()


class TetMesh:
    """A GAMer 2 TetMesh wrapping one of our pygamer.TetMesh (.mesh gives it back)."""

    def __init__(self, mesh):
        if not isinstance(mesh, _core.TetMesh):
            raise TypeError(f"TetMesh(mesh): mesh must be a pygamer.TetMesh, got {type(mesh).__name__}")
        self._t = mesh

    @property
    def mesh(self):
        """Our pygamer.TetMesh under this one."""
        return self._t

    nVertices = count("n_vertices", "Number of vertices.")
    nEdges = count("n_edges", "Number of edges.")
    nFaces = count("n_faces", "Number of triangles.")
    nCells = count("n_cells", "Number of tetrahedra.")

    def extractSurface(self):
        """The boundary triangles (those of one tetrahedron) as a SurfaceMesh wound outward, with their
        markers; its vertices are the boundary vertices only, renumbered 0..n-1."""
        T = self._t.cells.astype(np.int64)
        faces = T[:, _OUTWARD_FACES].reshape(-1, 3)
        keys = _row_keys(faces)
        _, first, counts = np.unique(keys, return_index=True, return_counts=True)
        boundary = faces[np.sort(first[counts == 1])]
        markers = np.zeros(len(boundary), dtype=np.int32)
        _, at_boundary, at_marked = np.intersect1d(_row_keys(boundary), _row_keys(self._t.faces.astype(np.int64)),
                                                   assume_unique=True, return_indices=True)
        markers[at_boundary] = self._t.face_markers[at_marked]
        used, local = np.unique(boundary, return_inverse=True)
        surface = _core.SurfaceMesh._from_arrays(np.ascontiguousarray(self._t.vertices[used]),
                                                 local.reshape(-1, 3).astype(np.int64), markers)[0]
        surface.domain_marker = 0
        return SurfaceMesh._of(surface)

    def __repr__(self):
        return f"<pygamer.gamer2.TetMesh: {self.nVertices} vertices, {self.nCells} tetrahedra>"
