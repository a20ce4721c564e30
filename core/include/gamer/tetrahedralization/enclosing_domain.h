#pragma once
// An enclosing domain (box or sphere) around surfaces, for tetrahedralizing the space outside them
// (e.g. solvent around a protein, GAMer 2 paper Fig. 4). The result is a closed triangle surface with
// outward faces (positive signed volume) and its own marker on every face; its triangles have about the
// mean edge length of the enclosed surfaces, so the tetrahedralization grades evenly.
//
// * Box: the axis-aligned bounding box of all vertices, grown by the margin on every side; each side is
//   a grid of squares split into two triangles (mean edge = 1.138 x square side, set to the target).
// * Sphere: centred at the bounding-box centre, radius = farthest vertex + margin; a geodesic sphere
//   (icosahedron with every face split n x n, projected), n chosen so the mean edge length is
//   closest to the target.
#include <vector>

#include "gamer/mesh/mesh_arrays.h"

namespace gamer {

enum class EnclosingShape { kBox, kSphere };

struct EnclosingDomainOptions {
  EnclosingShape shape = EnclosingShape::kBox;
  double margin = 0.5;    // gap between the surfaces and the domain
  bool relative = true;   // true: margin is a fraction of the largest bounding-box side; false: length
  double edge_length = 0; // target edge length; 0 = mean edge length of the enclosed surfaces
  int marker = 1;         // marker of every face of the domain
};

struct EnclosingDomainStats {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  // the box (or the sphere's bounding box)
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;       // sphere only
  double margin = 0.0;       // absolute margin used
  double edge_length = 0.0;  // target edge length used
  double mean_edge = 0.0;    // mean edge length of the result
  std::size_t vertices = 0, faces = 0;
};

// Throws MeshError when no surface has a vertex, the margin is negative, or the target edge length
// is not positive (or cannot be derived: surfaces without faces and edge_length = 0).
SurfaceArrays enclosing_domain(const std::vector<SurfaceArrays>& surfaces, const EnclosingDomainOptions& options = {},
                               EnclosingDomainStats* stats = nullptr);

// Mean edge length of a surface (each undirected edge once).
double mean_edge_length(const SurfaceArrays& surface);

}  // namespace gamer
