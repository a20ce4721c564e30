"""Tetrahedralization of SurfaceMesh domains into a TetMesh, and writing it in FEM formats.

    import pygamer
    box.domain_marker = 1                 # cytosol
    sphere.is_hole = True                 # or sphere.domain_marker = 2 for a second region
    tets, stats = pygamer.tetrahedralize([box, sphere], max_radius_edge_ratio=1.3)
    paths = pygamer.write_tet(tets, "out/cell", formats=("dolfin_xml", "xdmf", "vtu"))

A thin layer over pygamer._core.tetrahedralize (docs/tetrahedralization.md): each SurfaceMesh gives
one domain (its vertices, faces, face markers and domain settings domain_marker, is_hole, max_volume,
region_point); options are the fields of pygamer._core.TetOptions as keywords.
"""
import os

from . import _core, _validate
from ._core import SurfaceMesh, TetMesh
from .vertex_curvature import (check_point_data, write_dolfin_vertex_function, write_vtu_point_data,
                               write_xdmf_point_data)

# Format key -> (writer, the file name it is given from the stem, whether the format stores vertex markers).
_WRITERS = {
    "dolfin_xml": (_core.write_dolfin_xml, ".xml", True),
    "xdmf": (_core.write_xdmf, ".xdmf", True),
    "vtu": (_core.write_vtu, ".vtu", True),
    "gmsh": (_core.write_gmsh, ".msh", False),
    "tetgen": (_core.write_tetgen, "", True),          # stem.node, stem.ele, stem.face
    "comsol": (_core.write_comsol_mphtxt, ".mphtxt", False),
}
#: The format keys write_tet accepts (exported as pygamer.TET_FORMATS).
FORMATS = tuple(_WRITERS)
#: {option: (lowest, highest)}: the closed ranges tetrahedralize checks its numeric options against
#: first (highest None = no upper bound; gradation is size_field's); the Blender add-on's bounds are
#: these (exported as pygamer.TET_OPTION_BOUNDS).
OPTION_BOUNDS = _core.TET_OPTION_BOUNDS
#: The formats that carry per-vertex values, write_tet's point_data (exported as
#: pygamer.TET_POINT_DATA_FORMATS); the others get none.
POINT_DATA_FORMATS = ("dolfin_xml", "xdmf", "vtu")
_POINT_DATA_WRITERS = {"xdmf": write_xdmf_point_data, "vtu": write_vtu_point_data}


def domain_dict(surface):
    """The _core.tetrahedralize domain dict of a SurfaceMesh (its arrays and domain settings)."""
    if not isinstance(surface, SurfaceMesh):
        raise TypeError(f"expected a pygamer.SurfaceMesh, got {type(surface).__name__}")
    return {"V": surface.vertices, "F": surface.faces, "markers": surface.markers,
            "marker": surface.domain_marker, "is_hole": surface.is_hole,
            "max_volume": surface.max_volume, "region_point": surface.region_point}


def _options(options):
    return _validate.options(_core.TetOptions, options, "tetrahedralize", nested={"size_field": _core.SizeField})


def check_options(**options):
    """The checks tetrahedralize makes of its options, alone (for a batch run that must stop before
    its first object): ValueError naming the unknown option or the bad value."""
    _core.check_tet_options(_options(options))


def tetrahedralize(surfaces, progress=None, **options):
    """Tetrahedralize closed surfaces; returns (TetMesh, stats).

    surfaces  a SurfaceMesh or a list of them, one per domain (nested ones allowed: a box around
              organelles); each uses its domain_marker (the cell marker of its tets), is_hole
              (no tets inside), max_volume (None = no bound) and region_point (None = found
              automatically). Face markers become the markers of the boundary/interface faces;
              each vertex gets the largest marker of its faces (mesh.vertex_markers; see
              docs/tetrahedralization.md, "Vertex markers").
    progress  optional callable(fraction, message) -> bool; returning False cancels
              (pygamer.Cancelled is raised).
    options   fields of pygamer._core.TetOptions: max_radius_edge_ratio=1.3,
              min_dihedral_angle=10, optimization_level=2, optimization_max_dihedral=165,
              keep_input_surface=True,
              max_volume=None, second_order=False, time_limit=0 (none), quality=True,
              unmarked_boundary_vertex_marker=0, size_field=None, ...
              size_field: a dict with the fields of pygamer._core.SizeField (surface_size=None,
              the local boundary edge lengths; gradation; max_size=None, no cap): tetrahedra
              grow with the distance from the marked faces (docs/tetrahedralization.md,
              "Size field").

    stats is the core's stats dict (counts, switches, region points, timings; with quality,
    stats["bounds"] says whether every tet meets the asked bounds: "met", and otherwise a
    "message" naming how many tets miss which bound, the worst one's place and the cause) plus
    "unmarked_faces" (boundary/interface faces with marker 0, which the TetMesh does not keep)
    and, with second_order, "edge_nodes" ((c, 6) int32, mid-edge vertices per cell).
    Raises ValueError for an unknown option or a bad option value (naming it; checked before any
    work), MeshError (invalid input, naming the domain and faces; TetGen errors and crashes),
    Cancelled, TypeError for domains that are not SurfaceMeshes.
    """
    opts = _options(options)
    if isinstance(surfaces, SurfaceMesh):
        surfaces = [surfaces]
    surfaces = list(surfaces)
    for s in surfaces:
        if not isinstance(s, SurfaceMesh):
            raise TypeError(f"tetrahedralize: expected a pygamer.SurfaceMesh, got {type(s).__name__}")
    if not surfaces:
        raise ValueError("tetrahedralize: no surfaces given")
    result = _core.tetrahedralize_mesh(surfaces, opts, progress=progress)
    stats = dict(result["stats"])
    stats["unmarked_faces"] = result["unmarked_faces"]
    if "edge_nodes" in result:
        stats["edge_nodes"] = result["edge_nodes"]
    return result["mesh"], stats


def write_tet(mesh, path_stem, formats=("dolfin_xml",), cell_names=None, face_names=None, point_data=None):
    """Write a TetMesh in each of `formats` (keys of pygamer.TET_FORMATS: dolfin_xml, xdmf, vtu,
    gmsh, tetgen, comsol) to path_stem + the format's extension (.xml, .xdmf + .h5, .vtu +
    _faces.vtu, .msh, .node/.ele/.face, .mphtxt). cell_names / face_names ({marker: name}) name the
    Gmsh physical groups. The vertex markers go to the formats that have a place for them (all but
    gmsh and comsol, see docs/exports.md). point_data ({name: (n,) values per vertex}, such as
    {"curvature": boundary_vertex_curvature(...)}) goes next to the mesh in the formats of
    pygamer.TET_POINT_DATA_FORMATS: <stem>_<name>.xml (a DOLFIN vertex MeshFunction),
    <stem>_<name>.xdmf (legacy dolfin's vertex MeshFunction layout, meshio's point data) and point
    arrays in both VTU files; gmsh, tetgen and comsol files carry none. Returns the list of files written. The folder of path_stem
    must exist. Raises ValueError for an unknown format or bad point data, TypeError for a mesh that is
    not a TetMesh and FileError when a file cannot be written."""
    if isinstance(formats, str):
        formats = (formats,)
    unknown = [f for f in formats if f not in _WRITERS]
    if unknown:
        raise ValueError(f"write_tet: unknown format(s) {', '.join(map(repr, unknown))} "
                         f"(known: {', '.join(FORMATS)})")
    if not isinstance(mesh, TetMesh):
        raise TypeError(f"write_tet: expected a pygamer.TetMesh, got {type(mesh).__name__}")
    stem = os.fspath(path_stem)
    if point_data:
        point_data = check_point_data(mesh, point_data, "write_tet")   # before any file is written
    arrays = (mesh.vertices, mesh.cells, mesh.cell_markers, mesh.faces, mesh.face_markers)
    vertex_markers = mesh.vertex_markers
    written = []
    for key in formats:
        writer, ext, stores_vertex_markers = _WRITERS[key]
        if point_data and key in _POINT_DATA_WRITERS:   # these write the mesh with the values
            written += _POINT_DATA_WRITERS[key](stem + ext, mesh, point_data)
            continue
        extra = {"vertex_markers": vertex_markers} if stores_vertex_markers else {}
        if key == "gmsh":
            extra.update(cell_names=cell_names, face_names=face_names)
        written += writer(stem + ext, *arrays, **extra)
        if point_data and key == "dolfin_xml":           # DOLFIN reads each value set from a file of its own
            for name, values in point_data.items():
                written += write_dolfin_vertex_function(f"{stem}_{name}.xml", mesh, values, name)
    return written
