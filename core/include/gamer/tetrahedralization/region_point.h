#pragma once
// Inside/outside tests on closed triangle surfaces and region points of nested domains.
//
// The generalized winding number (A. Jacobson, L. Kavan, O. Sorkine-Hornung, "Robust inside-outside
// segmentation using generalized winding numbers", SIGGRAPH 2013) sums the signed solid angles of the
// faces (A. van Oosterom, J. Strackee, "The solid angle of a plane triangle", IEEE TBME 30(2), 1983);
// it is +-1 inside a closed surface and 0 outside, for any shape, thin or not convex.
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/types.h"

namespace gamer {

struct Domain;

// Winding number of the surface (V, F) around p: +1 inside a counter-clockwise closed surface, -1
// inside a clockwise one, 0 outside.
double winding_number(const std::vector<Vec3>& vertices, const std::vector<Triangle>& faces, const Vec3& p);

// True if p is inside the closed surface: the winding number, rounded, is odd. This ignores the
// orientation of each component, so a surface of two nested spheres encloses the shell between them.
bool point_inside(const SurfaceArrays& surface, const Vec3& p);

// For each domain, points strictly inside it and outside every domain nested in it (the points from
// which TetGen spreads the region attribute or carves the hole): one per connected component of the
// domain's surface, since TetGen spreads an attribute only within one connected region. A given
// region_point is checked and used alone. Candidates: from the centroids of the largest faces of each
// component (then of a spread of others), half way to the nearest surface of any domain along the
// normal, on both sides; each candidate is verified with winding numbers, so thin and non-convex
// shapes work. Throws MeshError naming the domain (and component) when no point is found or a given
// point is outside its domain.
std::vector<std::vector<Vec3>> find_region_points(const std::vector<Domain>& domains);

}  // namespace gamer
