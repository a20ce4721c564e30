#pragma once
// Self-intersections of a triangle surface and the exact geometric predicates behind them.
//
// Predicates: orient2d / orient3d with a floating-point filter and an exact fallback, after
// Shewchuk ("Adaptive precision floating-point arithmetic and fast robust geometric predicates",
// Discrete Comput. Geom. 18, 1997): the determinant is first evaluated in double precision and its
// sign accepted when |det| exceeds Shewchuk's a-priori error bound (errboundA); otherwise it is
// recomputed exactly with floating-point expansions (Two-Sum, Two-Product via fma,
// Grow-Expansion, Scale-Expansion). The sign is therefore always the sign of the exact determinant
// of the double inputs. (Our own implementation of the published arithmetic, not Shewchuk's code.)
//
// Triangle-triangle test: two closed triangles intersect iff an edge of one meets the other (the
// intersection is convex, so its extreme points lie on an edge), each edge test done with orient3d
// signs (and orient2d in a coordinate projection when coplanar). Faces are compared as point sets:
// touching counts as intersecting.
//
// Adjacency (which pairs are excluded): two faces that share vertex *handles* are tested only for
// contact outside what they share:
//   * sharing an edge: they intersect iff they are coplanar and lie on the same side of the edge
//     (folded over onto each other);
//   * sharing one vertex v: they intersect iff the edge of either face opposite v meets the other
//     face (this catches fans that cross, and faces that cross elsewhere);
//   * sharing three vertices (only possible in raw arrays): always reported.
// Faces whose corners are exactly collinear (zero area) have no plane and are skipped; the
// degenerate-face check in quality.h reports them.
//
// Spatial index: a BVH over face boxes (bvh.h); every face queries it in parallel (OpenMP) and
// tests candidates of higher index, so the cost is O(n log n + k). The result is sorted and does
// not depend on the number of threads.
#include <array>
#include <utility>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/mesh/surface_mesh.h"

namespace gamer {

namespace predicates {
// Sign (+1, 0, -1) of ((b - a) x (c - a)) . (d - a): +1 when d lies on the side of the plane abc that
// the normal of the counter-clockwise triangle abc points to. Exact.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
// Sign of (b - a) x (c - a) in the plane: +1 when a, b, c turn counter-clockwise. Exact.
int orient2d(double ax, double ay, double bx, double by, double cx, double cy);

// True when the closed segment ab and the closed triangle pqr share a point (exact). False for an
// exactly degenerate (collinear) triangle.
bool segment_intersects_triangle(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q, const Vec3& r);
// True when the two closed triangles share a point (exact); false if either is degenerate.
bool triangles_intersect(const std::array<Vec3, 3>& t, const std::array<Vec3, 3>& u);
// Two faces given by corner positions and vertex names (equal names are one shared vertex), under
// the adjacency rules above: what self_intersections reports for the pair. False if either face
// is degenerate. For checking a few faces after a local change (smoothing guards).
bool faces_intersect(const std::array<Vec3, 3>& t, const Triangle& t_names, const std::array<Vec3, 3>& u,
                     const Triangle& u_names);
// True when the triangle's corners are exactly collinear (or coincide).
bool triangle_degenerate(const Vec3& p, const Vec3& q, const Vec3& r);
}  // namespace predicates
// These predicates are the library's only ones: the tetrahedralization pre-flight checks
// (tetrahedralization/tet_plc.cpp) use them and intersecting_face_pairs below too.

struct SelfIntersectionOptions {
  ProgressCallback progress;  // optional; returning false throws gamer::Cancelled
  double tolerance = 0.0;     // also report pairs where a vertex of one face that the other does not
                              // share lies closer than this to the other face (nearly coincident
                              // faces); 0 = exact intersections only
  std::size_t max_pairs = 0;  // stop once this many pairs are known and return the first max_pairs in
                              // (f, g) order (the same pairs as a full search would list first);
                              // 0 = all pairs
};

struct FacePair {
  Index f, g;      // face rows, f < g
  bool intersect;  // true: the faces intersect; false: only closer than the tolerance
};

// Intersecting pairs of non-adjacent faces (in the sense above) of a mesh, as face handles, each pair
// (f, g) with f < g, sorted. With options.tolerance > 0 nearly coincident pairs are included too.
std::vector<std::pair<FaceId, FaceId>> self_intersections(const SurfaceMesh& mesh,
                                                           const SelfIntersectionOptions& options = {});
// The same on raw arrays (faces given by row; shared vertices are shared indices). Pairs of face
// rows (i, j), i < j, sorted. Throws MeshError for a face index out of range.
std::vector<std::pair<Index, Index>> self_intersections(const SurfaceArrays& arrays,
                                                         const SelfIntersectionOptions& options = {});
// The array variant with each pair classified: intersecting, or (tolerance > 0) only nearly
// coincident. Sorted by (f, g). Throws MeshError for a face index out of range.
std::vector<FacePair> intersecting_face_pairs(const SurfaceArrays& arrays, const SelfIntersectionOptions& options = {});
// Brute-force O(n^2) reference of the array variant (same rules and box pre-check, no spatial
// index); for tests.
std::vector<std::pair<Index, Index>> self_intersections_brute_force(const SurfaceArrays& arrays);

// Faces that take part in at least one pair, sorted.
std::vector<Index> faces_in_pairs(const std::vector<std::pair<Index, Index>>& pairs);

}  // namespace gamer
