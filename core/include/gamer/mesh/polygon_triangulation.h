#pragma once
// Optimal triangulation of a closed, possibly non-planar polygon without inserting vertices, by
// dynamic programming over sub-polygons (Klincsek 1980; Barequet & Sharir 1995; used for hole
// filling by Liepa, "Filling holes in meshes", SGP 2003). O(n^3) time, O(n^2) memory.
//
// Two objectives, both lexicographic pairs (smaller is better):
//   * max_min_angle: (cosine of the smallest interior angle, sum over the triangles of the cosine
//     of their smallest angle) -- the cosine is decreasing on [0, pi], so this maximises the
//     smallest angle, then prefers triangulations whose other triangles are good too. Best for
//     the small, nearly planar link polygons of vertex removal (coarsening).
//   * min_dihedral: (largest dihedral angle between adjacent triangles, including the ones across
//     the polygon edges to the outside faces, total area): Liepa's weight, best for holes, whose
//     loops can be far from planar.
// Validity is checked per triangle, so the optimum is taken over valid triangulations only: a chord
// may be refused (an edge that already exists in the mesh would become a duplicate or a
// non-manifold edge), a triangle may be refused (degenerate, folded against a reference normal or
// against the normal given for one of its polygon edges).
//
// Orientation: corners are given in the order in which the new triangles must traverse the
// polygon's edges; every output triangle (i, j, k) has i < j < k and so traverses (i, i+1) from i
// to i+1 and the closing edge from n-1 to 0.
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "gamer/types.h"

namespace gamer {

enum class TriangulationObjective { max_min_angle, min_dihedral };

struct PolygonTriangulationOptions {
  TriangulationObjective objective = TriangulationObjective::max_min_angle;
  // Each triangle's unit normal n must satisfy n . reference_normal > min_reference_dot when a
  // (non-zero) reference normal is given. 0 = no triangle may face away from it (no fold).
  double min_reference_dot = 0.0;
  // A triangle containing polygon edge i must satisfy n . edge_normals[i] > min_edge_dot when edge
  // normals are given. For vertex removal they are the normals of the removed faces (0 = no fold);
  // for holes they are the normals of the outside faces (-0.5 allows dihedral angles up to 120 deg).
  double min_edge_dot = 0.0;
  // Triangles with twice-area below this fraction of the squared longest edge are degenerate.
  double degenerate_ratio = 1e-12;
};

struct PolygonInput {
  std::vector<Vec3> points;               // corners in traversal order, n >= 3
  std::vector<Vec3> edge_normals;         // empty, or n unit normals: entry i belongs to edge (i, i+1 mod n)
  Vec3 reference_normal = Vec3::Zero();   // zero = no reference
  // May corners i < j (not adjacent) be joined? Asked only of the chords of the best triangulation
  // (and of every chord when it refuses one of those), so it may be costly.
  std::function<bool(int, int)> chord_allowed;
  std::function<bool(int, int, int)> triangle_allowed;   // extra per-triangle test (i < j < k)
};

struct PolygonTriangulation {
  bool ok = false;                         // false: no valid triangulation exists
  std::vector<std::array<int, 3>> triangles;  // n - 2 triangles of corner indices, i < j < k
  double min_angle = 0;                    // smallest interior angle (radians) of the result
  double max_dihedral = 0;                 // largest dihedral (radians), min_dihedral objective only
};

// Reusable scratch memory of the dynamic programme (so that many small calls do not allocate).
struct PolygonTriangulationScratch {
  std::vector<double> primary, secondary;
  std::vector<int> apex;
  std::vector<Vec3> normal;  // unit normal of the chosen apex triangle of each sub-polygon
};

// Best valid triangulation of the polygon (see the header comment). Never throws for geometric
// reasons; an impossible polygon returns ok = false.
PolygonTriangulation triangulate_polygon(const PolygonInput& input, const PolygonTriangulationOptions& options = {},
                                         PolygonTriangulationScratch* scratch = nullptr);

}  // namespace gamer
