#pragma once
// Independent checks of surface validity for the molecule/volume/contour tests: closed (every edge in
// exactly two faces), consistently oriented (the two faces use the edge in opposite directions),
// manifold vertices (the faces around a vertex form one fan), no degenerate faces, no duplicate
// vertex positions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "gamer/mesh/mesh_arrays.h"

namespace gamer::testing {

inline ::testing::AssertionResult is_closed_oriented_manifold(const SurfaceArrays& s) {
  if (s.faces.empty()) return ::testing::AssertionFailure() << "no faces";
  std::map<std::pair<Index, Index>, int> directed;
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const auto& t = s.faces[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      return ::testing::AssertionFailure() << "degenerate face " << f;
    for (int k = 0; k < 3; ++k) {
      if (t[k] >= s.vertices.size()) return ::testing::AssertionFailure() << "face " << f << " index out of range";
      if (++directed[{t[k], t[(k + 1) % 3]}] > 1)
        return ::testing::AssertionFailure() << "directed edge " << t[k] << "-" << t[(k + 1) % 3]
                                             << " used twice (orientation or non-manifold), face " << f;
    }
  }
  for (const auto& [e, n] : directed) {
    if (!directed.count({e.second, e.first}))
      return ::testing::AssertionFailure() << "boundary edge " << e.first << "-" << e.second;
  }
  // Vertex fans: link edges of each vertex must form a single cycle.
  std::vector<std::vector<std::pair<Index, Index>>> link(s.vertices.size());
  for (const auto& t : s.faces)
    for (int k = 0; k < 3; ++k) link[t[k]].push_back({t[(k + 1) % 3], t[(k + 2) % 3]});
  for (std::size_t v = 0; v < link.size(); ++v) {
    if (link[v].empty()) return ::testing::AssertionFailure() << "unreferenced vertex " << v;
    std::map<Index, Index> next;
    for (auto [a, b] : link[v]) next[a] = b;
    Index start = link[v][0].first, cur = start;
    std::size_t steps = 0;
    do {
      cur = next[cur];
      ++steps;
    } while (cur != start && steps <= link[v].size());
    if (steps != link[v].size())
      return ::testing::AssertionFailure() << "non-manifold vertex " << v << " (" << link[v].size()
                                           << " faces, fan of " << steps << ")";
  }
  std::vector<std::array<double, 3>> p;
  for (const auto& x : s.vertices) p.push_back({x.x(), x.y(), x.z()});
  std::sort(p.begin(), p.end());
  if (std::adjacent_find(p.begin(), p.end()) != p.end())
    return ::testing::AssertionFailure() << "duplicate vertex positions";
  return ::testing::AssertionSuccess();
}

inline double volume_of(const SurfaceArrays& s) {
  double v = 0;
  for (const auto& f : s.faces) v += s.vertices[f[0]].dot(s.vertices[f[1]].cross(s.vertices[f[2]]));
  return v / 6.0;
}

// Smallest corner angle of the faces, in degrees (180 for no faces).
inline double smallest_angle_deg(const SurfaceArrays& s) {
  double worst = 180;
  for (const auto& f : s.faces)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = s.vertices[f[(k + 1) % 3]] - s.vertices[f[k]];
      const Eigen::Vector3d w = s.vertices[f[(k + 2) % 3]] - s.vertices[f[k]];
      worst = std::min(worst, std::atan2(u.cross(w).norm(), u.dot(w)) * 180 / 3.14159265358979323846);
    }
  return worst;
}

inline std::string data_dir() {
  const char* d = std::getenv("GAMER_DATA_DIR");
  return d ? d : GAMER_DATA_DIR;
}

}  // namespace gamer::testing
