#pragma once
// Hole filling after Liepa, "Filling holes in meshes" (Eurographics SGP 2003):
//   1. boundary loops: every boundary edge (one face) gives a hole half-edge running against its
//      face; a vertex with exactly one incoming and one outgoing hole half-edge continues a loop.
//      Loops through any other vertex (a pinch or bow-tie on the boundary, or faces that disagree
//      on orientation) are reported with their vertices and left open, never crashed on;
//   2. each loop of at most max_hole_edges edges is triangulated without new vertices by the
//      dynamic programme of triangulate_polygon minimising (largest dihedral angle, area), with no
//      chord that already exists as an edge and no triangle folding back by more than 120 degrees
//      against the face across a loop edge (retried without that bound if nothing passes);
//   3. refine (optional): a patch triangle with centroid c is split in three at c when, for each
//      corner m, density * |c - v_m| exceeds both sigma(c) and sigma(v_m), where sigma of a loop
//      vertex is the mean length of its edges before filling and sigma(c) the mean of the
//      corners' (Liepa's rule, density = sqrt 2), and its area exceeds twice that of an
//      equilateral triangle of edge sigma(c) (our addition: no child is smaller than 2/3 of the
//      target, and a hole whose DP triangles already match the surrounding size gets no vertex);
//      after each round the patch's interior edges are
//      swapped while the two opposite angles sum to more than pi (Delaunay-like relaxation).
//      Triangles of a hole whose loop edges match the surrounding mesh are not split, so a small
//      hole (e.g. the pentagon left by removing a valence-5 vertex) gets no new vertex;
//   4. fair (optional): the new vertices solve the discrete thin-plate equation L^2 x = 0 (uniform
//      umbrella operator, the loop and the rest of the mesh fixed), so the patch continues the
//      surrounding curvature instead of staying flat; then one more relaxation pass.
// New faces get options.marker (default 0 = unmarked; GAMer gave them -1).
#include <cstdint>
#include <vector>

#include "gamer/mesh/surface_mesh.h"

namespace gamer {

enum class HoleStatus : std::uint8_t {
  filled = 0,
  too_large = 1,              // more than max_hole_edges edges
  nonmanifold = 2,            // the loop passes a vertex with several boundary fans, or orientation disagrees
  no_valid_triangulation = 3, // every triangulation would duplicate an edge or a face
};
const char* to_string(HoleStatus s);

struct FillHolesOptions {
  std::size_t max_hole_edges = 1000;  // loops with more edges are left open (reported too_large); 0 = none filled
  int marker = kUnmarked;             // marker of every new face
  bool refine = true;                 // insert vertices so new edges match the surrounding edge length
  bool fair = true;                   // thin-plate fairing of the inserted vertices (refine only)
  double density = 1.4142135623730951;  // Liepa's alpha: larger = more (smaller) new triangles
  ProgressCallback progress;          // per hole; returning false throws Cancelled (mesh unchanged)
};

struct HoleReport {
  HoleStatus status = HoleStatus::filled;
  std::vector<Index> loop;  // loop vertices in order (for nonmanifold: every vertex of the boundary component)
  std::size_t faces_added = 0, vertices_added = 0;
};

struct FillHolesStats {
  std::size_t holes_found = 0, holes_filled = 0;
  std::size_t faces_added = 0, vertices_added = 0;
  std::vector<HoleReport> holes;       // one per boundary component, in order of the smallest vertex handle
  std::vector<Index> unfilled_vertices;  // sorted vertices of every hole left open (any reason)
  double min_angle_new_deg = 180;      // smallest angle among the new faces
};

// Throws MeshError for a non-finite or non-positive density.
FillHolesStats fill_holes(SurfaceMesh& mesh, const FillHolesOptions& options = {});

}  // namespace gamer
