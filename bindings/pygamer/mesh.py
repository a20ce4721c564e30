"""SurfaceMesh and TetMesh construction and file I/O with validated inputs."""
import os

import numpy as np

from . import _core, _validate
from ._core import SurfaceMesh, TetMesh


def _surface_from_arrays(V, F, markers=None, return_report=False):
    """Build a SurfaceMesh from arrays.

    V: (n, 3) float vertex positions (finite). F: (m, 3) integer faces, rows of V, counter-clockwise
    seen from outside. markers: optional (m,) integer face markers (0 = unmarked).
    Faces with the vertex set of an earlier face are dropped; with return_report=True the result is
    (mesh, report) where report["duplicate_faces_dropped"], ["dropped_faces"], ["duplicate_of"] say
    which. Raises ValueError for wrong shapes, dtypes, indices or non-finite coordinates.
    Vertex i of V is row i of mesh.vertices.
    """
    V = _validate.vertices(V)
    F = _validate.indices(F, V.shape[0], 3)
    markers = _validate.markers(markers, F.shape[0])
    mesh, report = SurfaceMesh._from_arrays(V, F, markers)
    return (mesh, report) if return_report else mesh


def _set_vertices(self, V):
    """Replace every vertex position; V: (n_vertices, 3) float. Raises ValueError for another shape
    or non-finite coordinates."""
    V = _validate.vertices(V)
    if V.shape[0] != self.n_vertices:
        raise ValueError(f"V must have shape ({self.n_vertices}, 3) (one row per vertex), got shape {V.shape}")
    self._set_vertices(V)


def _set_markers(self, markers):
    """Replace every face marker; markers: (n_faces,) integer. Raises ValueError for another shape,
    a non-integer dtype or values beyond 32 bits."""
    self._set_markers(_validate.markers(markers, self.n_faces))


def _tet_from_arrays(V, T, cell_markers=None, faces=None, face_markers=None, vertex_markers=None):
    """Build a TetMesh. V (n,3) float; T (c,4) integer, positively oriented; cell_markers (c,);
    faces (k,3) triangles of the mesh to mark and face_markers (k,); vertex_markers (n,) integer
    (None = all 0, unmarked). Raises ValueError for wrong shapes, dtypes or indices, MeshError for a
    face that is not a triangle of the cells."""
    V = _validate.vertices(V)
    T = _validate.indices(T, V.shape[0], 4, name="T", what="cell")
    cell_markers = _validate.markers(cell_markers, T.shape[0], name="cell_markers", what="cell")
    if faces is None:
        faces = np.zeros((0, 3), dtype=np.int64)
        face_markers = np.zeros(0, dtype=np.int32)
    faces = _validate.indices(faces, V.shape[0], 3, name="faces")
    face_markers = _validate.markers(face_markers, faces.shape[0], name="face_markers")
    vertex_markers = _validate.markers(vertex_markers, V.shape[0], name="vertex_markers", what="vertex")
    mesh, _ = TetMesh._from_arrays(V, T, cell_markers, faces, face_markers, vertex_markers)
    return mesh


def read(path, groups_as_markers=True, return_report=False):
    """Read a surface mesh (.off, .obj, .ply, .stl, .mesh, .vtk; format from the extension).

    OBJ groups (g/usemtl) become markers 1, 2, ... when groups_as_markers. Raises FileError naming
    the file and line on bad input. With return_report=True returns (mesh, report) where report
    merges what the reader did (polygons triangulated, vertices welded, ...) and what building
    dropped (duplicate faces).
    """
    V, F, markers, file_report = _core.read_surface_arrays(os.fspath(path), groups_as_markers)
    mesh, build_report = _surface_from_arrays(V, F, markers, return_report=True)
    return (mesh, {**file_report, **build_report}) if return_report else mesh


def _write(self, path, binary=True):
    """Write the mesh; the format comes from the extension (.off, .obj, .ply, .stl, .mesh, .vtk). Markers
    are kept by PLY (face property "marker"), OBJ (groups) and VTK (CELL_DATA marker); binary applies to
    PLY, STL and VTK. Raises FileError when the file cannot be written (the folder must exist) or
    the extension is unknown."""
    _core.write_surface_arrays(os.fspath(path), self.vertices, self.faces, self.markers, binary)


SurfaceMesh.from_arrays = staticmethod(_surface_from_arrays)
SurfaceMesh.set_vertices = _set_vertices
SurfaceMesh.set_markers = _set_markers
SurfaceMesh.write = _write
TetMesh.from_arrays = staticmethod(_tet_from_arrays)
