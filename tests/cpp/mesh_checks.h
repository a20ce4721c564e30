#pragma once
// Helpers shared by the C++ tests: invariants every mesh operation must keep.
#include <gtest/gtest.h>

#include "gamer/geometry.h"
#include "gamer/surface_mesh.h"

namespace gamer::testing {

inline double enclosed_volume(const SurfaceMesh& mesh) { return signed_volume(mesh); }

}  // namespace gamer::testing

#include <map>
#include <numeric>

namespace gamer::testing {

// Number of edge-connected components of the faces of each marker.
inline std::map<int, std::size_t> marker_region_counts(const SurfaceMesh& mesh) {
  std::vector<Index> parent(mesh.capacity<2>());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](Index a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  mesh.for_each<1>([&](EdgeId e) {
    const auto faces = mesh.up(e);
    for (std::size_t i = 1; i < faces.size(); ++i)
      if (mesh.data(faces[i]).marker == mesh.data(faces[0]).marker) {
        const Index a = root(faces[0].index), b = root(faces[i].index);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
  });
  std::map<int, std::size_t> out;
  mesh.for_each<2>([&](FaceId f) {
    if (root(f.index) == f.index) ++out[mesh.data(f).marker];
  });
  return out;
}

// The invariants every conditioning operation keeps: storage valid, no more non-manifold edges or
// vertices than before, orientation consistent where it was.
struct SurfaceInvariants {
  std::size_t nonmanifold_edges = 0, nonmanifold_vertices = 0, inconsistent_edges = 0;
  explicit SurfaceInvariants(const SurfaceMesh& m) {
    const TopologyReport t = topology(m);
    nonmanifold_edges = t.nonmanifold_edges.size();
    nonmanifold_vertices = t.nonmanifold_vertices.size();
    inconsistent_edges = t.inconsistent_edges.size();
  }
  void expect_kept_by(const SurfaceMesh& m) const {
    EXPECT_NO_THROW(m.validate());
    const TopologyReport t = topology(m);
    EXPECT_LE(t.nonmanifold_edges.size(), nonmanifold_edges);
    EXPECT_LE(t.nonmanifold_vertices.size(), nonmanifold_vertices);
    EXPECT_LE(t.inconsistent_edges.size(), inconsistent_edges);
  }
};

// Smallest interior angle in degrees, computed with acos of the law of cosines (independent of the
// atan2 form the library uses).
inline double min_angle_deg_independent(const SurfaceMesh& m) {
  double best = 180;
  m.for_each<2>([&](FaceId f) {
    const auto p = corners(m, f);
    for (int i = 0; i < 3; ++i) {
      const Vec3 u = (p[(i + 1) % 3] - p[i]).normalized(), w = (p[(i + 2) % 3] - p[i]).normalized();
      best = std::min(best, std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * 180.0 / M_PI);
    }
  });
  return best;
}

}  // namespace gamer::testing
