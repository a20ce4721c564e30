#pragma once
// Tetrahedralization of one or more nested domains with TetGen 1.5 (H. Si, "TetGen, a Delaunay-based
// quality tetrahedral mesh generator", ACM TOMS 41(2), 2015; switches as in the TetGen 1.5 user manual).
//
// Each Domain is a closed triangle surface. A non-hole domain becomes a TetGen region whose attribute is
// its marker; a hole domain becomes a TetGen hole (no tets inside it). Domains may be nested (a cytosol
// box around organelles): the region of a domain is the inside of its surface minus the insides of the
// domains nested in it. Surfaces may share faces (interfaces); the shared faces are put into the PLC once.
// Face markers become facet markers and come back as the markers of the boundary and interface faces.
//
// TetGen runs in a forked child process (TetOptions::isolate, default on): its abort, segfault,
// out-of-memory or endless loop ends the child only and becomes a gamer::MeshError in the caller; the
// result comes back through a pipe. Cancellation (progress callback returns false) and the time limit
// kill the child.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/tetrahedralization/tet_bounds.h"
#include "gamer/types.h"

namespace gamer {

struct Domain {
  SurfaceArrays surface;               // closed surface; markers per face (empty = all kUnmarked)
  int marker = 1;                      // region attribute of the tets of this domain (cell marker)
  bool is_hole = false;                // true: no tets inside this surface
  std::optional<double> max_volume;    // per-region volume bound (TetGen regionlist + switch a)
  std::optional<Vec3> region_point;    // a point of the region; found automatically when empty
};

// Target edge lengths that grow with the distance from the marked faces (TetOptions::size_field; TetGen -m
// on a background mesh, docs/tetrahedralization.md "Size field"). The sources are the vertices of the faces
// whose marker is not kUnmarked (of all faces when none is marked); the size at x is
// min(max_size, min over the sources s of size(s) + (gradation - 1) d(s, x)).
struct SizeField {
  std::optional<double> surface_size;  // edge length at the sources, > 0; empty: each source's mean edge length
  double gradation = 1.3;              // size ratio of neighbouring tets, >= 1 (1 = the surface size everywhere)
  std::optional<double> max_size;      // largest edge length, > 0 and >= surface_size; empty = no cap
};

struct TetOptions {
  bool quality = true;                   // refine for quality (TetGen q); false: only the CDT
  double max_radius_edge_ratio = 1.3;    // TetGen q<ratio>: bound on circumradius / shortest edge
  double min_dihedral_angle = 10.0;      // TetGen q<ratio>/<angle>: minimum dihedral angle, degrees
  int optimization_level = 2;            // TetGen O<level>, 0..10 (0 = no optimisation)
  double optimization_max_dihedral = 165.0;  // TetGen o/<angle>, degrees in (90, 180): TetGen's optimisation
                                         // pass works on the tets whose largest dihedral angle exceeds it
                                         // (165 = TetGen's own default). 150 reaches most slivers (they have
                                         // both a tiny and a near-180 degree angle) and so the dihedral bound,
                                         // but its smoothing breaks radius-edge and volume bounds
                                         // (docs/tetrahedralization.md, "Quality bounds")
  bool keep_input_surface = true;        // TetGen Y: no Steiner points on the input faces
  std::optional<double> max_volume;      // TetGen a<volume>: global bound on tet volume
  bool second_order = false;             // TetGen o2: 10-node tets (TetResult::edge_nodes)
  double epsilon = 1.0e-8;               // TetGen T: relative tolerance of its coplanarity tests
  double time_limit = 0.0;               // seconds; 0 = no limit. The child is killed when exceeded
  bool quiet = true;                     // false: keep TetGen's log in TetStats::log
  bool isolate = true;                   // run TetGen in a forked child (crash isolation)
  std::size_t memory_limit = 0;          // bytes of address space TetGen may add in the child; 0 = none
  bool check_input = true;               // pre-flight checks (closed, manifold, intersections, ...)
  double coincidence_tolerance = 1e-9;   // near-coincidence distance, relative to the bbox diagonal
  std::string extra_switches;            // appended verbatim to the generated TetGen switches
  int unmarked_boundary_vertex_marker = kUnmarked;  // vertex marker of the vertices that lie on unmarked
                                                    // boundary/interface faces only (see boundary_vertex_markers)
  std::optional<SizeField> size_field;   // TetGen m: tets grow away from the marked faces (needs quality)
};

// The closed range of a numeric option (check_tet_options); hi = infinity when there is no upper bound.
struct TetOptionBounds {
  const char* name;
  double lo, hi;
};
// The one table of those ranges; the Blender add-on's properties take theirs from it too (through
// pygamer.TET_OPTION_BOUNDS, tests/blender/test_tetrahedralize.py). min_dihedral_angle stops at the regular
// tetrahedron's 70.53 degrees; optimization_max_dihedral is an angle of TetGen's o/.
inline constexpr TetOptionBounds kTetOptionBounds[] = {
    {"max_radius_edge_ratio", 0.0, std::numeric_limits<double>::infinity()},
    {"min_dihedral_angle", 0.0, 70.5},
    {"optimization_level", 0.0, 10.0},
    {"optimization_max_dihedral", 90.0, 180.0},
    {"time_limit", 0.0, std::numeric_limits<double>::infinity()},
    {"gradation", 1.0, std::numeric_limits<double>::infinity()},
};

// Checks the option values against kTetOptionBounds and the rules above (max_volume, epsilon and the size
// field's lengths > 0, a size field only with quality); throws InvalidArgument naming the option and the
// value ("tetrahedralize: min_dihedral_angle must be in [0, 70.5] degrees, got 80"). tetrahedralize calls it
// first, before it builds anything.
void check_tet_options(const TetOptions& options);

struct TetStats {
  std::size_t num_vertices = 0, num_cells = 0, num_faces = 0;
  std::size_t num_regions = 0, num_holes = 0;
  std::size_t input_vertices = 0, input_faces = 0;  // of the PLC after welding shared vertices/faces
  std::string switches;                  // the TetGen switches used
  std::vector<Vec3> region_points;       // of the non-hole domains, in domain order (one or more each)
  std::vector<Vec3> hole_points;         // of the hole domains, in domain order
  double check_seconds = 0;              // pre-flight checks and region point search (the geometric
                                         // checks run while the TetGen child works, when isolated)
  double tetgen_seconds = 0;             // TetGen itself (measured in the child)
  double total_seconds = 0;              // whole call
  long child_max_rss_kb = 0;             // peak resident memory of the TetGen child (isolate only)
  long rss_at_fork_kb = 0;               // resident memory of the caller when it forked (shared with the
                                         // child at first, so part of child_max_rss_kb)
  std::string log;                       // TetGen's output when quiet == false (last 1 MB)
  TetBoundsReport bounds;                // with quality: whether every cell meets the asked radius-edge and
                                         // dihedral bounds, and if not where and why (gamer/tetrahedralization/tet_bounds.h)
};

// The cell edges (pairs of corners) of TetResult::edge_nodes, in order.
inline constexpr int kEdgeNodeOrder[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};

struct TetResult {
  TetArrays mesh;  // mesh.vertex_markers: boundary_vertex_markers of the faces (and edge nodes)
  // With second_order: for cell c, the vertices at the midpoints of its edges in the order
  // kEdgeNodeOrder of mesh.cells[c] (the VTK quadratic tetra / Gmsh order).
  std::vector<std::array<Index, 6>> edge_nodes;
  TetStats stats;
};

// Tetrahedralizes the domains. Throws MeshError naming the domain and faces for invalid input (not
// closed, non-manifold, self-intersecting, duplicate or nearly coincident faces, crossing domains,
// region point outside its domain), for TetGen errors (its int codes translated) and for a crashed or
// killed TetGen; Cancelled when the progress callback returns false. The vertices of the result start
// with the welded input vertices in input order (domain 0 first).
TetResult tetrahedralize(const std::vector<Domain>& domains, const TetOptions& options = {},
                         const ProgressCallback& progress = {});

// Vertex markers of a tetrahedral mesh from its boundary and interface faces, in linear time. A vertex of
// one or more faces with a marker other than kUnmarked gets the largest of those markers (so where
// boundaries meet, the larger marker wins; the rule does not depend on face order); a vertex of unmarked
// faces only gets `unmarked_boundary`; every other vertex (interior) gets kUnmarked. With edge_nodes
// (10-node cells, in kEdgeNodeOrder of `cells`), the midside node of a face edge counts as a vertex of that
// face. This is what TetGen's pointmarkerlist gives for its Steiner points on facets (the facet marker),
// with a fixed rule where facets meet. Throws MeshError when a face or cell refers to a vertex out of
// range or the sizes of faces/face_markers or cells/edge_nodes differ.
std::vector<int> boundary_vertex_markers(std::size_t num_vertices, const std::vector<Triangle>& faces,
                                         const std::vector<int>& face_markers, int unmarked_boundary = kUnmarked,
                                         const std::vector<Tetrahedron>& cells = {},
                                         const std::vector<std::array<Index, 6>>& edge_nodes = {});

// The TetGen switch string the (checked) options give (without the region/volume switches chosen from domains).
std::string tetgen_switches(const TetOptions& options, bool regions, bool region_volumes);

// Message for an int thrown by TetGen (its terminatetetgen codes 1..5, 10).
std::string tetgen_error_message(int code);

// Pre-flight checks alone; throws MeshError as tetrahedralize does.
void check_tet_domains(const std::vector<Domain>& domains, double coincidence_tolerance = 1e-9);

namespace testing {
// Test-only hook: make the next isolated TetGen child misbehave before it runs TetGen.
enum class ChildFault { none, abort, segfault, hang, exit_nonzero, out_of_memory, throw_int };
void set_tetgen_child_fault(ChildFault fault);
}  // namespace testing

}  // namespace gamer
