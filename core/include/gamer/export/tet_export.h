#pragma once
// Writers of tetrahedral meshes (TetArrays) for FEM and simulation tools, and of marked surfaces for
// MCell. Every writer returns the paths it wrote and throws FileError(path, 0, why) when a file cannot be
// written. Coordinates are written with full precision (shortest representation that reads back to the
// same double). Unmarked faces (marker kUnmarked = 0) are not written as tagged facets by any writer
// except the TetGen .face file (where 0 is TetGen's own "no boundary marker"). Vertex markers
// (TetArrays::vertex_markers) are written only when given, by the DOLFIN, XDMF, VTU and TetGen writers;
// Gmsh and COMSOL have no place for them; see docs/exports.md.
#include <map>
#include <string>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"

namespace gamer {

// Names of markers for formats with named groups (Gmsh physical names, MCell regions). Markers without
// a name get "domain_<m>" (cells) and "boundary_<m>" (faces).
struct MarkerNames {
  std::map<int, std::string> cells;
  std::map<int, std::string> faces;
};

// Legacy DOLFIN XML (FEniCS <= 2019): <mesh> with vertices and cells, and <domains> holding the cell markers
// (mesh_value_collection dim 3), the marked facets (dim 2) and the vertex markers other than 0 (dim 0) as
// (cell_index, local_entity, value). Cells are written with sorted vertices, as DOLFIN orders them, so
// local_entity i is the facet opposite the i-th smallest vertex, or the i-th smallest vertex (DOLFIN/UFC
// numbering). Type "uint" unless a marker is negative ("int", which DOLFIN's mesh domains do not read).
std::vector<std::string> write_dolfin_xml(const std::string& path, const TetArrays& mesh);

// XDMF 3 + HDF5 in the layout dolfinx 0.5 writes and reads: Grid "mesh" (/Mesh/mesh/geometry,
// /Mesh/mesh/topology), Grid "cell_tags", Grid "facet_tags" and, with vertex markers, Grid "vertex_tags"
// (PolyVertex; vertices with marker 0 untagged) (/MeshTags/<name>/topology and Values).
// The .h5 file is written beside the .xdmf file (same stem). Read back with XDMFFile.read_mesh(name="mesh")
// and read_meshtags(mesh, name="cell_tags" / "facet_tags" / "vertex_tags").
std::vector<std::string> write_xdmf(const std::string& path, const TetArrays& mesh);

// VTK XML unstructured grid (ASCII): the tets with cell data "cell_markers" in `path`, and the marked faces
// (triangles, cell data "face_markers") in <stem>_faces.vtu beside it; both with point data "vertex_markers"
// when given.
std::vector<std::string> write_vtu(const std::string& path, const TetArrays& mesh);

// Gmsh MSH 4.1 ASCII: one volume entity per cell marker and one surface entity per face marker, each in a
// physical group whose tag is the marker and whose name comes from `names`. Markers must be >= 0; cells
// with marker 0 belong to no physical group, unmarked faces are not written.
std::vector<std::string> write_gmsh(const std::string& path, const TetArrays& mesh, const MarkerNames& names = {});

// TetGen .node/.ele/.face (0-based): `base` without extension; .node has the vertex marker as boundary
// marker when given, .ele one attribute (the cell marker), .face one boundary marker per face (all faces of
// the mesh, 0 for unmarked).
std::vector<std::string> write_tetgen(const std::string& base, const TetArrays& mesh);

// COMSOL Multiphysics text mesh (.mphtxt, version 0.1, class Mesh version 4): tet and tri element types,
// geometric entity indices = cell markers and face markers (marked faces only).
std::vector<std::string> write_comsol_mphtxt(const std::string& path, const TetArrays& mesh);

// MCell MDL geometry of a surface: `object_name POLYGON_LIST` with VERTEX_LIST, ELEMENT_CONNECTIONS (0-based)
// and DEFINE_SURFACE_REGIONS, one region per non-zero face marker (named by `names.faces`).
std::vector<std::string> write_mcell_mdl(const std::string& path, const SurfaceArrays& surface,
                                         const std::string& object_name = "object",
                                         const MarkerNames& names = {});

}  // namespace gamer
