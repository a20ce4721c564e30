"""Legacy DOLFIN XML tetrahedral meshes read into our TetMesh, for GAMer 2's readDolfin.

Our core writes this format (export_dolfin) but has no reader; this one is Python's XML parser over
the file, so it reads any valid layout (GAMer 2's regex reader could not read its own writer's
output). <domains> collections become our markers: dim 2 (cell_index, local_entity = the corner the
face is opposite) face markers, dim 3 cell markers, dim 0 (cell_index, local_entity = the corner)
vertex markers. GAMer 2 wrote unmarked as -1; like 0, it is our unmarked.
"""
import os
import xml.etree.ElementTree as ET

import numpy as np

from ._core import FileError
from .mesh import TetMesh


def _fail(path, what):
    return FileError(f"{path}: {what}")


def _collections(root):
    """{dim: (cell_index, local_entity, value) int64 arrays} of the <domains> mesh_value_collections."""
    out = {}
    for c in root.iter("mesh_value_collection"):
        rows = [(int(v.get("cell_index")), int(v.get("local_entity")), int(v.get("value"))) for v in c.iter("value")]
        out[int(c.get("dim"))] = np.array(rows, dtype=np.int64).reshape(-1, 3)
    return out


def read_tets(path):
    """Our TetMesh from a DOLFIN XML file (vertices, tetrahedra, domains). Raises FileError naming the
    file for XML it cannot parse or a mesh that is not made of tetrahedra."""
    path = os.fspath(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise _fail(path, f"line {e.position[0]}: not XML ({e})") from None
    except OSError as e:
        raise _fail(path, f"cannot be read ({e.strerror})") from None
    mesh = root.find("mesh")
    if mesh is None or mesh.get("celltype") != "tetrahedron":
        raise _fail(path, "expected <mesh celltype=\"tetrahedron\"> in <dolfin>")
    try:
        vs = [(int(v.get("index")), float(v.get("x")), float(v.get("y")), float(v.get("z")))
              for v in mesh.iter("vertex")]
        cs = [(int(c.get("index")), *(int(c.get(f"v{i}")) for i in range(4))) for c in mesh.iter("tetrahedron")]
        domains = _collections(mesh)
    except (TypeError, ValueError) as e:
        raise _fail(path, f"a vertex, tetrahedron or value lacks a number ({e})") from None
    V = np.zeros((len(vs), 3))
    vs = np.array(vs).reshape(-1, 4)
    V[vs[:, 0].astype(np.int64)] = vs[:, 1:]
    cs = np.array(cs, dtype=np.int64).reshape(-1, 5)
    T = np.zeros((len(cs), 4), dtype=np.int64)
    T[cs[:, 0]] = cs[:, 1:]

    def unmarked_as_0(values):
        return np.where(values == -1, 0, values).astype(np.int32)

    cell_markers = np.zeros(len(T), dtype=np.int32)
    if 3 in domains:
        cell_markers[domains[3][:, 0]] = unmarked_as_0(domains[3][:, 2])
    faces, face_markers = np.zeros((0, 3), np.int64), np.zeros(0, np.int32)
    if 2 in domains:
        d = domains[2]
        corners = T[d[:, 0]]
        keep = np.arange(4)[None, :] != d[:, 1][:, None]       # the face opposite corner local_entity
        faces, face_markers = corners[keep].reshape(-1, 3), unmarked_as_0(d[:, 2])
        faces, face_markers = faces[face_markers != 0], face_markers[face_markers != 0]
    vertex_markers = np.zeros(len(V), dtype=np.int32)
    if 0 in domains:
        d = domains[0]
        vertex_markers[T[d[:, 0], d[:, 1]]] = unmarked_as_0(d[:, 2])
    # DOLFIN does not require positively oriented cells; ours does (swapping two corners turns one over).
    a, b, c, e = (V[T[:, i]] for i in range(4))
    negative = np.einsum("ij,ij->i", b - a, np.cross(c - a, e - a)) < 0
    T[negative] = T[negative][:, [1, 0, 2, 3]]
    return TetMesh.from_arrays(V, T, cell_markers, faces, face_markers, vertex_markers)
