#pragma once
// Exact triangle-triangle intersection tests and a grid search for intersecting faces of a mesh.
//
// Signs of orient3d/orient2d are exact: a floating-point filter with Shewchuk's error bounds, falling
// back to the exact expansion arithmetic of the predicates compiled into libtet (J. R. Shewchuk,
// "Adaptive precision floating-point arithmetic and fast robust geometric predicates", DCG 18, 1997).
// The triangle test reduces to closed segment-triangle tests (edges of one against the other), with the
// coplanar case handled in 2D, as in O. Devillers, P. Guigue, "Faster triangle-triangle intersection
// tests", INRIA RR-4488 (2002) in spirit.
#include <utility>
#include <vector>

#include "gamer/types.h"

namespace gamer {

// Exact sign of det[b-a, c-a, d-a]: +1 if d is above the counter-clockwise triangle abc, -1 below, 0
// coplanar.
int orient3d_sign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Exact sign of the 2D orientation of (a, b, c), given as (x, y) pairs.
int orient2d_sign(const double* a, const double* b, const double* c);

// Closed segment pq against closed triangle abc (touching counts). abc must not be degenerate.
bool segment_intersects_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c);

// Closed triangles (touching counts), no knowledge of shared vertices.
bool triangles_intersect(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& q0, const Vec3& q1,
                         const Vec3& q2);

// Faces f and g of a mesh intersect other than in the vertices and the edge they share by index: two
// faces with a common edge intersect iff they are coplanar and folded onto each other; with one common
// vertex iff they meet elsewhere too. Faces with three common vertices (duplicates) return true.
bool mesh_faces_intersect(const std::vector<Vec3>& vertices, const Triangle& f, const Triangle& g);

// True if the three vertices of the face are collinear (exactly) or two of them coincide.
bool triangle_degenerate(const Vec3& a, const Vec3& b, const Vec3& c);

// Squared distance of p to the closed triangle abc.
double point_triangle_distance_squared(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

struct FacePairSearchOptions {
  std::size_t max_pairs = 16;   // stop after this many reported pairs (0 = all)
  double tolerance = 0.0;       // also report pairs with a non-shared vertex closer than this to the
                                // other face (nearly coincident); 0 = exact intersections only
};

struct FacePair {
  Index f, g;                   // f < g
  bool intersect;               // true: the faces intersect; false: only closer than the tolerance
};

// Pairs of faces that intersect improperly (see mesh_faces_intersect) or come closer than the
// tolerance. A uniform grid over the face bounding boxes keeps it near-linear for meshes of evenly
// sized faces. Degenerate faces are skipped (check them with triangle_degenerate).
std::vector<FacePair> find_intersecting_faces(const std::vector<Vec3>& vertices,
                                              const std::vector<Triangle>& faces,
                                              const FacePairSearchOptions& options = {});

}  // namespace gamer
