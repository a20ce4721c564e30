#pragma once
// Helpers shared by the C++ tests: invariants every mesh operation must keep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "gamer/mesh/surface_mesh.h"

namespace gamer::testing {

inline double enclosed_volume(const SurfaceMesh& mesh) { return signed_volume(mesh); }

// Number of edge-connected regions of the faces of each marker (faces join across an edge whose
// two faces both carry that marker).
inline std::map<int, int> marker_regions(const SurfaceMesh& m) {
  std::vector<Index> parent(m.capacity<2>());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](Index a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  m.for_each<1>([&](EdgeId e) {
    std::vector<FaceId> f = m.up(e);
    for (std::size_t i = 1; i < f.size(); ++i)
      if (m.data(f[0]).marker == m.data(f[i]).marker) parent[root(f[i].index)] = root(f[0].index);
  });
  std::map<int, std::set<Index>> roots;
  m.for_each<2>([&](FaceId f) { roots[m.data(f).marker].insert(root(f.index)); });
  std::map<int, int> out;
  for (auto& [marker, r] : roots) out[marker] = static_cast<int>(r.size());
  return out;
}

inline std::map<int, std::size_t> marker_counts(const SurfaceMesh& m) {
  std::map<int, std::size_t> out;
  m.for_each<2>([&](FaceId f) { ++out[m.data(f).marker]; });
  return out;
}

// The invariants of a mesh operation that must not damage topology: valid storage, no new
// non-manifold edge or vertex, orientation still consistent, marker regions not split.
struct TopologySnapshot {
  std::size_t nonmanifold_edges, nonmanifold_vertices, inconsistent;
  std::map<int, int> regions;
  long long euler;
};
inline TopologySnapshot snapshot(const SurfaceMesh& m) {
  return {m.nonmanifold_facets().size(), m.nonmanifold_vertices().size(), m.orientation().inconsistent_facets,
          marker_regions(m), m.euler_characteristic()};
}
inline void expect_topology_kept(const SurfaceMesh& m, const TopologySnapshot& before) {
  EXPECT_NO_THROW(m.validate());
  const TopologySnapshot after = snapshot(m);
  EXPECT_LE(after.nonmanifold_edges, before.nonmanifold_edges);
  EXPECT_LE(after.nonmanifold_vertices, before.nonmanifold_vertices);
  EXPECT_LE(after.inconsistent, before.inconsistent);
  EXPECT_EQ(after.regions, before.regions);
  EXPECT_EQ(after.euler, before.euler);
}

// Bitwise equality of two meshes' arrays (positions, faces, markers).
inline bool same_arrays(const SurfaceMesh& a, const SurfaceMesh& b) {
  const SurfaceArrays x = to_arrays(a), y = to_arrays(b);
  return x.vertices == y.vertices && x.faces == y.faces && x.markers == y.markers;
}

// Unit icosphere with every vertex moved radially by a uniform factor in [1 - amount, 1 + amount]
// (fixed seed, portable: raw mt19937 draws).
inline SurfaceArrays noisy_sphere(int level, double amount, unsigned seed = 42) {
  SurfaceArrays a = icosphere(level);
  std::mt19937 gen(seed);
  for (Vec3& p : a.vertices) {
    const double u = double(gen()) / 4294967295.0;  // [0, 1]
    p *= 1.0 + amount * (2 * u - 1);
  }
  return a;
}

// Splits every `every`-th face 1 -> 3 at its centroid: valence-3 vertices and poor angles, the kind
// of irregular mesh edge flips repair.
inline SurfaceArrays centroid_split(SurfaceArrays a, std::size_t every) {
  const std::size_t nf = a.faces.size();
  for (std::size_t f = 0; f < nf; f += every) {
    const Triangle t = a.faces[f];
    const Index c = static_cast<Index>(a.vertices.size());
    a.vertices.push_back((a.vertices[t[0]] + a.vertices[t[1]] + a.vertices[t[2]]) / 3.0);
    a.faces[f] = {t[0], t[1], c};
    a.faces.push_back({t[1], t[2], c});
    a.faces.push_back({t[2], t[0], c});
    if (!a.markers.empty()) {
      a.markers.push_back(a.markers[f]);
      a.markers.push_back(a.markers[f]);
    }
  }
  return a;
}

// Largest distance of a vertex from the unit sphere.
inline double max_sphere_deviation(const SurfaceMesh& m) {
  double d = 0;
  m.for_each<0>([&](VertexId v) { d = std::max(d, std::abs(position(m, v).norm() - 1.0)); });
  return d;
}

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
