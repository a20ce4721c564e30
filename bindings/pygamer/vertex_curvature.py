"""Surface curvature carried onto a tetrahedral mesh's vertices, and written where FEM codes read it.

    tets, _ = pygamer.tetrahedralize([box, sphere])
    kh = pygamer.boundary_vertex_curvature(tets, [box, sphere])          # (n,) float64, interior 0
    pygamer.write_dolfin_vertex_function("cell_curvature.xml", tets, kh)  # MeshFunction("double", mesh, path)
    pygamer.write_vtu_point_data("cell.vtu", tets, {"curvature": kh})
    pygamer.write_xdmf_point_data("cell.xdmf", tets, {"curvature": kh})  # + cell_curvature.xdmf
    pygamer.write_tet(tets, "cell", formats=("dolfin_xml", "xdmf", "vtu"), point_data={"curvature": kh})

SMART (and GAMer 2's curvatureMDSBtoDolfin before it) reads the mean curvature of the membranes as a
vertex function of the volume mesh. A tet vertex is matched to a surface vertex by its coordinates,
exactly: TetGen copies input points bit for bit and, with keep_input_surface (Y, the default), adds no
Steiner points on the input faces, so every surface vertex is a tet vertex. Our TetMesh carries no
surface-vertex map, and coordinates are what survive a round trip through files as well.
"""
import os
import re

import numpy as np

from . import _core
from .report import curvature

__all__ = ["boundary_vertex_curvature", "write_dolfin_vertex_function", "write_vtu_point_data",
           "write_xdmf_point_data"]

QUANTITIES = ("mean", "gaussian", "k1", "k2", "deviatoric")
_NAME = re.compile(r"[A-Za-z_][\w-]*")   # an XML attribute and part of a file name


def _require_tets(tets, where):
    if not isinstance(tets, _core.TetMesh):
        raise TypeError(f"{where}: expected a pygamer.TetMesh, got {type(tets).__name__}")


def _vertex_values(tets, values, where):
    values = np.asarray(values, dtype=np.float64)
    if values.shape != (tets.n_vertices,):
        raise ValueError(f"{where}: values must have shape ({tets.n_vertices},) (one per tet vertex), "
                         f"got {values.shape}")
    if not np.isfinite(values).all():
        row = int(np.flatnonzero(~np.isfinite(values))[0])
        raise ValueError(f"{where}: value of vertex {row} is {values[row]} (must be finite)")
    return values


def boundary_vertex_curvature(tets, surfaces, method="mdsb", quantity="mean", **options):
    """Per tet vertex (n,) float64: the curvature of the surface vertex at the same coordinates, 0 for a
    vertex on no surface (the interior).

    tets      the TetMesh tetrahedralize made from `surfaces`
    surfaces  a SurfaceMesh or a list of them (the domains given to tetrahedralize)
    method    "mdsb" (Meyer-Desbrun-Schroeder-Barr) or "jet", as pygamer.curvature
    quantity  mean (default), gaussian, k1, k2 or deviatoric
    options   pygamer.curvature's options (smoothing_passes, jet_degree, jet_rings)

    Sign as pygamer.curvature: mean curvature is positive on a sphere whose faces wind outward (+1/R).
    A vertex shared by several surfaces (an interface given twice) takes the first surface's value.
    Raises ValueError naming the first surface vertex that is not a tet vertex (the surfaces were moved,
    or tetrahedralized with keep_input_surface=False), TypeError for wrong mesh types, and the errors of
    pygamer.curvature.
    """
    _require_tets(tets, "boundary_vertex_curvature")
    if isinstance(surfaces, _core.SurfaceMesh):
        surfaces = [surfaces]
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity must be one of {', '.join(QUANTITIES)}, got {quantity!r}")
    points, values, origin = [], [], []
    for i, s in enumerate(surfaces):
        c = curvature(s, method, **options)[quantity]
        used = np.unique(s.faces.ravel())      # isolated input points are not tetrahedralized: skip them
        points.append(s.vertices[used])
        values.append(c[used])
        origin.append(np.column_stack([np.full(used.size, i), used]))
    n_tet = tets.n_vertices
    if not points:
        return np.zeros(n_tet)
    S, kS, origin = np.concatenate(points), np.concatenate(values), np.concatenate(origin)
    # One numbering of all distinct coordinates (an exact comparison, vectorized): a surface point's
    # number leads to the tet vertex with the same number, or to none (-1).
    ids = np.unique(np.concatenate([tets.vertices, S]), axis=0, return_inverse=True)[1].reshape(-1)
    tet_of_id = np.full(ids.max() + 1, -1, dtype=np.int64)
    tet_of_id[ids[:n_tet]] = np.arange(n_tet)
    tet_row = tet_of_id[ids[n_tet:]]
    missing = np.flatnonzero(tet_row < 0)
    if missing.size:
        k = missing[0]
        raise ValueError(f"boundary_vertex_curvature: {missing.size} surface vertices are not vertices of the "
                         f"tet mesh, the first vertex {origin[k, 1]} of surface {origin[k, 0]} at "
                         f"{tuple(S[k])} (were the surfaces moved after tetrahedralize, or "
                         "keep_input_surface=False?)")
    out = np.zeros(n_tet)
    # The first surface point at a tet vertex gives its value (np.unique's index is the first occurrence).
    _, first = np.unique(tet_row, return_index=True)
    out[tet_row[first]] = kS[first]
    return out


def _vertex_cells(tets):
    """(cell, local vertex) for each vertex: its first cell and its position among that cell's ascending
    vertex numbers (DOLFIN sorts every cell's vertices, so this is its local_entity)."""
    T = np.sort(tets.cells.astype(np.int64), axis=1).ravel()
    vertex, first = np.unique(T, return_index=True)
    if vertex.size != tets.n_vertices:
        lone = np.setdiff1d(np.arange(tets.n_vertices), vertex)
        raise ValueError(f"{lone.size} vertices are in no tetrahedron (the first is {lone[0]}); DOLFIN cannot "
                         "address them")
    return first // 4, first % 4


def write_dolfin_vertex_function(path, tets, values, name="curvature"):
    """Write a legacy DOLFIN XML MeshFunction of dimension 0 (one double per vertex of `tets`) that
    dolfin reads with MeshFunction("double", mesh, path), mesh being dolfin.Mesh of the file
    pygamer.write_tet wrote for the same TetMesh. Layout as GAMer 2's curvatureMDSBtoDolfin:
    <mesh_function> holding a <mesh_value_collection type="double" dim="0">, every vertex given (a
    collection that leaves a vertex out leaves its MeshFunction value undefined), values at full
    precision. Returns [path]. Raises ValueError for values of the wrong shape or not finite, FileError
    when the file cannot be written."""
    _require_tets(tets, "write_dolfin_vertex_function")
    values = _vertex_values(tets, values, "write_dolfin_vertex_function")
    if not _NAME.fullmatch(name):
        raise ValueError(f"name must be a plain identifier (it is an XML attribute), got {name!r}")
    cell, local = _vertex_cells(tets)
    rows = "".join(f'      <value cell_index="{c}" local_entity="{e}" value="{v!r}" />\n'
                   for c, e, v in zip(cell.tolist(), local.tolist(), values.tolist()))
    text = ('<?xml version="1.0"?>\n<dolfin xmlns:dolfin="http://fenicsproject.org">\n  <mesh_function>\n'
            f'    <mesh_value_collection name="{name}" type="double" dim="0" size="{values.size}">\n'
            f'{rows}    </mesh_value_collection>\n  </mesh_function>\n</dolfin>\n')
    path = os.fspath(path)
    _write_text(path, text)
    return [path]


def check_point_data(tets, point_data, where):
    """{name: (n,) float64} from a point_data dict, each name a plain identifier (it becomes an XML
    attribute and a file name) other than vertex_markers, which the mesh writers use."""
    arrays = {}
    for key, values in point_data.items():
        if not isinstance(key, str) or not _NAME.fullmatch(key) or key == "vertex_markers":
            raise ValueError(f"{where}: point data name {key!r}: must be a plain identifier other than "
                             "vertex_markers")
        arrays[key] = _vertex_values(tets, values, f"{where}[{key!r}]")
    return arrays


def _write_text(path, text):
    try:
        with open(path, "w") as f:
            f.write(text)
    except OSError as e:
        raise _core.FileError(f"{path}: cannot be written ({e.strerror})") from None


def write_vtu_point_data(path, tets, point_data):
    """Write the TetMesh as pygamer.write_tet's VTU (path and <stem>_faces.vtu, with cell, face and vertex
    markers) and add each {name: (n,) values} of point_data as a Float64 point array to both files, so
    ParaView or meshio show it next to the markers. Returns the files written. Raises ValueError for
    values of the wrong shape or not finite, or a name already used, FileError when a file cannot be
    written."""
    _require_tets(tets, "write_vtu_point_data")
    arrays = check_point_data(tets, point_data, "write_vtu_point_data")
    # The core writer is reused for the mesh; it opens <PointData> for the vertex markers, which a
    # TetMesh always has, so the arrays go in right after that opening tag.
    paths = _core.write_vtu(os.fspath(path), tets.vertices, tets.cells, tets.cell_markers, tets.faces,
                            tets.face_markers, vertex_markers=tets.vertex_markers)
    blocks = "".join(f'        <DataArray type="Float64" Name="{key}" format="ascii">\n'
                     + "\n".join(map(repr, v.tolist())) + "\n        </DataArray>\n" for key, v in arrays.items())
    for p in paths:
        with open(p) as f:
            text = f.read()
        tag = re.search(r"<PointData[^>]*>\n", text)
        if tag is None:  # the core writer changed its layout: fail loudly rather than write no data
            raise _core.FileError(f"{p}: no <PointData> element to add point data to")
        _write_text(p, text[:tag.end()] + blocks + text[tag.end():])
    return paths


def write_xdmf_point_data(path, tets, point_data):
    """Write the TetMesh as pygamer.write_tet's XDMF (path and <stem>.h5, dolfinx's layout with the
    markers as meshtags) and, for each {name: (n,) values} of point_data, <stem>_<name>.xdmf: one
    Polyvertex grid of every vertex (in the mesh's order, coordinates from <stem>.h5) with the values as
    a Float64 node attribute, inline at full precision. That is the layout of legacy dolfin's vertex
    MeshFunction, so SMART's ParentMesh(..., curvature="<stem>_curvature.xdmf") and
    dolfin.XDMFFile.read(MeshFunction("double", mesh, 0)) read it, and meshio reads it as point data.
    dolfinx 0.5 reads no real-valued field back from XDMF (meshtags are int32): read the mesh from
    path and the values with meshio, and place them with mesh.geometry.input_global_indices
    (docs/exports.md). Returns the files written. Raises as write_vtu_point_data."""
    _require_tets(tets, "write_xdmf_point_data")
    arrays = check_point_data(tets, point_data, "write_xdmf_point_data")
    path = os.fspath(path)
    paths = _core.write_xdmf(path, tets.vertices, tets.cells, tets.cell_markers, tets.faces,
                             tets.face_markers, vertex_markers=tets.vertex_markers)
    stem, h5 = os.path.splitext(path)[0], os.path.basename(paths[1])
    n = tets.n_vertices
    for key, v in arrays.items():
        # "Polyvertex" as the XDMF model spells it: meshio knows no other spelling, dolfin reads both.
        text = ('<?xml version="1.0"?>\n<Xdmf Version="3.0">\n  <Domain>\n'
                f'    <Grid Name="{key}" GridType="Uniform">\n'
                f'      <Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1">\n'
                f'        <DataItem Dimensions="{n} 1" NumberType="Int" Format="XML">'
                + " ".join(map(str, range(n))) + '</DataItem>\n      </Topology>\n'
                '      <Geometry GeometryType="XYZ">\n'
                f'        <DataItem Dimensions="{n} 3" NumberType="Float" Precision="8" Format="HDF">'
                f'{h5}:/Mesh/mesh/geometry</DataItem>\n      </Geometry>\n'
                f'      <Attribute Name="{key}" AttributeType="Scalar" Center="Node">\n'
                f'        <DataItem Dimensions="{n}" NumberType="Float" Precision="8" Format="XML">\n'
                + "\n".join(map(repr, v.tolist())) + '\n        </DataItem>\n      </Attribute>\n'
                '    </Grid>\n  </Domain>\n</Xdmf>\n')
        _write_text(f"{stem}_{key}.xdmf", text)
        paths.append(f"{stem}_{key}.xdmf")
    return paths
