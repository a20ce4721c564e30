#pragma once
// Certificate that a patch of triangles does not intersect itself, for coarsening's intersection
// guard (coarsen_guard.h): one test for a whole neighbourhood instead of one per pair of its faces.
//
// The patch is projected onto the plane of its mean normal. When every triangle keeps its orientation
// there and the patch's boundary (its directed edges whose reverse is not in the patch) is one loop
// whose projection is a simple polygon, the projection is one to one: the number of projected
// triangles over a point is the winding number of the projected boundary around it (each triangle
// counts +1), which is 0 or 1 for a simple polygon; and two triangles whose projections touch without
// sharing a vertex name would cover a neighbourhood of the contact twice (around an interior edge or
// vertex the triangles cover a whole disc) or meet on the boundary, which a simple polygon rules out.
// So two triangles meet only where they share names, in the plane and therefore in space: no two
// intersect under the adjacency rules of intersections.h. Every test has a margin far above the
// rounding of the projected coordinates (errors relative to the patch's extent, since coordinates
// are taken from a vertex of the patch), so a certificate holds for the exact positions; a patch too
// close to the limits, or of more than 255 vertices (rows are bytes), is simply not certified.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gamer/mesh/surface_mesh.h"

namespace gamer::coarsen_detail {

// Scratch of patch_embedded, reused across calls.
struct PatchScratch {
  static constexpr std::uint8_t kNoRow = 255;  // a patch has at most 255 vertices
  std::vector<std::uint8_t> row;           // vertex handle -> row (kNoRow), reset after each call
  std::vector<Index> names;                // row -> name
  std::vector<std::array<Index, 3>> rows;  // per triangle, the rows of its corners
  std::vector<std::array<double, 2>> uv;   // row -> projected position
  std::vector<std::uint64_t> edge_bits;    // directed edges between rows, a bit each (all 0 between calls)
  std::vector<Index> next;                 // row -> next row along the boundary (kInvalidIndex)
  std::vector<Index> loop;                 // boundary rows in order
};

// Two unit vectors that, with the unit vector `normal`, make an orthonormal right-handed frame: the
// axes of a projection onto the plane normal to it.
inline std::array<Vec3, 2> plane_axes(const Vec3& normal) {
  const Vec3 e1 = (std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(normal).normalized();
  return {e1, normal.cross(e1)};
}

// Signed crossing of the segment p -> q (coordinates relative to a centre) with the ray x > 0, y = 0:
// +1 upwards, -1 downwards, 0 none; half-open in y, so a point on the ray counts once for the two
// segments that share it. Summed over a closed polygon: its winding number about the centre.
inline int ray_crossing(double px, double py, double qx, double qy) {
  if ((py < 0) == (qy < 0) || !(px + (qx - px) * (-py / (qy - py)) > 0)) return 0;
  return qy >= 0 ? 1 : -1;
}

// True when the patch (triangles by vertex names in winding order, at their positions in m; they need
// not be faces of m) is certified not to intersect itself (see above). False says nothing.
bool patch_embedded(const SurfaceMesh& m, const std::vector<Triangle>& patch, PatchScratch& s);

}  // namespace gamer::coarsen_detail
