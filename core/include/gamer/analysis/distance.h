#pragma once
// Fidelity of a surface to a reference: one-sided and symmetric Hausdorff distance and RMS distance
// between two triangle surfaces (e.g. before and after conditioning).
//
// Method (as in Metro, Cignoni, Rocchini, Scopigno, CGF 17, 1998): surface A is sampled at its
// vertices (those used by a face) and at points inside every face (the centroids of the n^2
// sub-triangles of a regular subdivision of order n = face_sample_order); each sample's distance to
// surface B is the exact point-to-triangle distance to the nearest face of B, found with a BVH
// (bvh.h) by branch and bound. The one-sided distance d(A, B) is the largest sample distance, its
// RMS the square root of the mean squared sample distance (vertex and face samples weigh alike).
// Symmetric: Hausdorff = max(d(A,B), d(B,A)); RMS over the samples of both sides together.
// "relative" values divide by the bounding-box diagonal of A and B together.
// Sampling gives a lower bound of the true Hausdorff distance that converges as the order grows.
#include <vector>

#include "gamer/analysis/bvh.h"
#include "gamer/mesh/mesh_arrays.h"
#include "gamer/mesh/surface_mesh.h"

namespace gamer {

// Closest point of triangle abc to p (exact regions: vertex, edge or interior).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// A triangle surface prepared for distance queries.
class SurfaceDistanceIndex {
 public:
  // Throws MeshError for a surface without faces or a face index out of range.
  explicit SurfaceDistanceIndex(const SurfaceArrays& surface);
  // Distance from p to the surface; closest (optional) receives the nearest point, face its row.
  double distance(const Vec3& p, Vec3* closest = nullptr, Index* face = nullptr) const;

 private:
  std::vector<Vec3> vertices_;
  std::vector<Triangle> faces_;
  Bvh bvh_;
};

struct DistanceOptions {
  int face_sample_order = 2;  // n: n^2 sample points per face (1 = the centroid); 0 = vertices only
};

struct OneSidedDistance {
  double max = 0, mean = 0, rms = 0;
  std::size_t samples = 0;
  Vec3 worst_point = Vec3::Zero();  // the sample of A farthest from B
};

struct SurfaceDistance {
  OneSidedDistance a_to_b, b_to_a;
  double hausdorff = 0, rms = 0;
  double diagonal = 0;  // bounding-box diagonal of A and B together
  double relative_hausdorff = 0, relative_rms = 0;
};

// Throws MeshError for an empty surface, a negative sample order, or a face index out of range.
OneSidedDistance one_sided_distance(const SurfaceArrays& a, const SurfaceArrays& b, const DistanceOptions& o = {});
SurfaceDistance surface_distance(const SurfaceArrays& a, const SurfaceArrays& b, const DistanceOptions& o = {});
SurfaceDistance surface_distance(const SurfaceMesh& a, const SurfaceMesh& b, const DistanceOptions& o = {});

}  // namespace gamer
