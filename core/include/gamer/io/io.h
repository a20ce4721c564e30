#pragma once
// Surface mesh readers and writers: OFF, OBJ, PLY, STL, Stiles/MCell .mesh and VTK legacy POLYDATA.
//
// Format facts used (no code from other projects):
//  * OFF: Geomview "OOGL file formats", section OFF: header keyword [ST][C][N][4][n]OFF (optional),
//    counts "NVertices NFaces NEdges", vertex lines, face lines "k v0 .. v(k-1) [colour]", 0-based.
//  * OBJ: Wavefront "Object Files (.obj)", Appendix B1 of the Advanced Visualizer manual: v/vt/vn/f
//    records, 1-based and negative (relative) indices, "\" line continuation, g and usemtl groups.
//  * PLY: Greg Turk, "The PLY Polygon File Format" (1994): header, elements, scalar and list
//    properties, ascii / binary_little_endian / binary_big_endian encodings.
//  * STL: 3D Systems "StereoLithography Interface Specification" (1989/1995): ASCII solid/facet/
//    outer loop/vertex records; binary = 80-byte header, uint32 count, 50 bytes per triangle
//    (normal, 3 vertices as little-endian float32, uint16 attribute).
//  * .mesh: the "Stiles" mesh format of the MCell mesh_tools (meshalyzer, meshheal, meshfuse):
//    one record a line, "Vertex <id> x y z" and "Face <id> v1 v2 v3" with integer (1-based) vertex
//    ids, which need not be contiguous (faces refer to ids, not positions).
//  * VTK: Kitware, "VTK File Formats" (VTK User's Guide, legacy format): "# vtk DataFile Version
//    x.y", title line, ASCII | BINARY (big-endian), "DATASET POLYDATA", POINTS n type, VERTICES /
//    LINES / POLYGONS / TRIANGLE_STRIPS n size (classic "k i0 .. ik-1" cells, or the 5.1
//    OFFSETS/CONNECTIVITY arrays), POINT_DATA / CELL_DATA with SCALARS, LOOKUP_TABLE, NORMALS,
//    VECTORS, TEXTURE_COORDINATES, COLOR_SCALARS, FIELD.
//
// Every reader error is a gamer::FileError whose what() is "<file>:<line>: <what was expected>"
// (line 0 for binary data, then the message names the byte offset). Readers never allocate more than
// the size of the file justifies, whatever its header claims. docs/file-formats.md is the user guide.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "gamer/error.h"
#include "gamer/mesh/mesh_arrays.h"

namespace gamer {

struct ReadOptions {
  // OBJ: faces after a "g NAME" or "usemtl NAME" statement get the marker of that group. Groups are
  // numbered 1, 2, ... in order of their first face; files written by GAMer ("g marker_<m>") get m back.
  // false: markers are left empty (all unmarked).
  bool groups_as_markers = true;
};

// What a reader did, beyond the arrays it returns.
struct ReadReport {
  std::string format;    // "off", "obj", "ply", "stl", "mesh", "vtk"
  std::string encoding;  // "ascii", "binary_little_endian" (PLY, STL), "binary_big_endian" (PLY, VTK)
  std::size_t input_vertices = 0;  // vertex records in the file (STL: 3 per triangle, before welding)
  std::size_t input_faces = 0;     // face records in the file (polygons, incl. the dropped ones)
  std::size_t polygons_triangulated = 0;     // input polygons with > 3 vertices, fan-triangulated
  std::size_t degenerate_faces_dropped = 0;  // faces with < 3 distinct vertices (e.g. "f 1// 2//")
  std::uint64_t first_degenerate_line = 0;   // line of the first dropped face (0: none, or binary)
  std::size_t first_degenerate_face = 0;     // 0-based record number of the first dropped face
  std::size_t degenerate_triangles_skipped = 0;  // fan triangles of a polygon that repeat a vertex
  std::size_t welded_vertices = 0;  // STL: vertex records merged because their coordinates are identical
  std::vector<std::string> group_names;  // OBJ: group_names[i] has marker group_markers[i]
  std::vector<int> group_markers;        // i+1, or m for GAMer's own "marker_<m>" groups
  std::string marker_property;           // PLY: face property read as markers; VTK: CELL_DATA array name
  // .mesh: faces naming a vertex id that no Vertex record defines are dropped (not an error).
  std::size_t missing_vertex_faces_dropped = 0;  // such faces
  std::size_t missing_vertex_ids = 0;            // distinct undefined ids they name
  std::uint64_t first_missing_vertex_line = 0;   // line of the first such face (0: none)
  // .mesh: lines that are neither a Vertex nor a Face record (e.g. a line cut in half) are skipped.
  std::size_t unrecognized_lines_skipped = 0;
  std::uint64_t first_unrecognized_line = 0;
  // VTK: VERTICES and LINES cells (not surface faces) skipped.
  std::size_t non_surface_cells_skipped = 0;
  std::vector<std::string> notes;        // things read but not kept (normals, colours, texture, ...)
};

struct WriteOptions {
  // PLY, STL and VTK: binary (true) or ASCII (false). PLY and VTK binary keep float64 coordinates
  // (exact); binary STL stores float32 by definition (coordinates are rounded), ASCII STL is exact.
  bool binary = true;
};

// Reads a surface mesh; the format comes from the file extension (.off .obj .ply .stl .mesh .vtk, any
// case).
// Polygons are fan-triangulated (v0, vi, vi+1) keeping their winding. markers is empty when the file
// holds none (OFF, STL, .mesh, OBJ without groups, PLY without an int face property marker/label, VTK
// without an integer CELL_DATA scalar named marker/label).
SurfaceArrays read_surface(const std::string& path, const ReadOptions& options = {},
                           ReadReport* report = nullptr);

// Writes a surface mesh; the format comes from the extension. Markers are written by PLY (int face
// property "marker"), OBJ ("g marker_<m>" groups) and VTK (CELL_DATA SCALARS marker int); OFF, STL and
// .mesh have no place for them.
// Throws MeshError if the arrays are inconsistent (index out of range, markers of the wrong length,
// non-finite coordinate), FileError if the file cannot be written.
void write_surface(const std::string& path, const SurfaceArrays& mesh, const WriteOptions& options = {});

// Per-format functions. `name` is used in error messages (usually the path).
SurfaceArrays read_off(std::istream& in, const std::string& name, ReadReport* report = nullptr);
SurfaceArrays read_obj(std::istream& in, const std::string& name, const ReadOptions& options = {},
                       ReadReport* report = nullptr);
SurfaceArrays read_ply(std::istream& in, const std::string& name, ReadReport* report = nullptr);
SurfaceArrays read_stl(std::istream& in, const std::string& name, ReadReport* report = nullptr);
SurfaceArrays read_mesh(std::istream& in, const std::string& name, ReadReport* report = nullptr);
SurfaceArrays read_vtk(std::istream& in, const std::string& name, ReadReport* report = nullptr);

// Same, from a buffer in memory (what the istream versions and read_surface call).
SurfaceArrays read_off_buffer(const char* data, std::size_t size, const std::string& name,
                              ReadReport* report = nullptr);
SurfaceArrays read_obj_buffer(const char* data, std::size_t size, const std::string& name,
                              const ReadOptions& options = {}, ReadReport* report = nullptr);
SurfaceArrays read_ply_buffer(const char* data, std::size_t size, const std::string& name,
                              ReadReport* report = nullptr);
SurfaceArrays read_stl_buffer(const char* data, std::size_t size, const std::string& name,
                              ReadReport* report = nullptr);
SurfaceArrays read_mesh_buffer(const char* data, std::size_t size, const std::string& name,
                               ReadReport* report = nullptr);
SurfaceArrays read_vtk_buffer(const char* data, std::size_t size, const std::string& name,
                              ReadReport* report = nullptr);

// Writers. `name` is used in error messages. `binary` as in WriteOptions.
void write_off(std::ostream& out, const SurfaceArrays& mesh, const std::string& name);
void write_obj(std::ostream& out, const SurfaceArrays& mesh, const std::string& name);
void write_ply(std::ostream& out, const SurfaceArrays& mesh, const std::string& name, bool binary = true);
void write_stl(std::ostream& out, const SurfaceArrays& mesh, const std::string& name, bool binary = true);
void write_mesh(std::ostream& out, const SurfaceArrays& mesh, const std::string& name);
// VTK: binary = big-endian double points / int cells (VTK's BINARY); ASCII otherwise.
void write_vtk(std::ostream& out, const SurfaceArrays& mesh, const std::string& name, bool binary = true);

// The format name ("off", "obj", "ply", "stl", "mesh", "vtk") for a path's extension; throws FileError otherwise.
std::string surface_format_from_path(const std::string& path);

}  // namespace gamer
