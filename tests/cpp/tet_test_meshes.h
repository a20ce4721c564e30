#pragma once
// Closed test surfaces with known volumes for the tetrahedralization and export tests.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/tetrahedralization/tetrahedralize.h"

namespace gamer::test {

// Axis-aligned box [lo, hi], 12 faces, counter-clockwise from outside; face markers all `marker`.
inline SurfaceArrays box_surface(const Vec3& lo, const Vec3& hi, int marker = 1) {
  SurfaceArrays s;
  for (int i = 0; i < 8; ++i)
    s.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    s.faces.push_back({Index(q[0]), Index(q[1]), Index(q[2])});
    s.faces.push_back({Index(q[0]), Index(q[2]), Index(q[3])});
  }
  s.markers.assign(s.faces.size(), marker);
  return s;
}

// Icosphere of the given subdivision level (20 * 4^level faces), counter-clockwise from outside.
inline SurfaceArrays sphere_surface(const Vec3& center, double radius, int level, int marker = 1) {
  SurfaceArrays s;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Triangle> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = Index(v.size() - 1);
    };
    std::vector<Triangle> g;
    for (const auto& tri : f) {
      Index a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  for (auto& p : v) s.vertices.push_back(center + radius * p);
  s.faces = f;
  s.markers.assign(f.size(), marker);
  return s;
}

// A domain of tetrahedralize: the surface, its region marker, hole or not.
inline Domain make_domain(SurfaceArrays s, int marker, bool hole = false) {
  Domain d;
  d.surface = std::move(s);
  d.marker = marker;
  d.is_hole = hole;
  return d;
}

// Signed volume of a closed surface by the divergence theorem.
inline double surface_volume(const SurfaceArrays& s) {
  double vol = 0;
  for (const auto& t : s.faces) vol += s.vertices[t[0]].dot(s.vertices[t[1]].cross(s.vertices[t[2]]));
  return vol / 6.0;
}

inline double tet_volume(const TetArrays& m, std::size_t c) {
  const auto& t = m.cells[c];
  const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &cc = m.vertices[t[2]], &d = m.vertices[t[3]];
  return (b - a).cross(cc - a).dot(d - a) / 6.0;
}

// Test-only OBJ reader: "v x y z" and triangular "f a b c" (a/b/c forms allowed), 1-based.
inline SurfaceArrays read_obj_triangles(const std::string& path) {
  SurfaceArrays s;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      double x, y, z;
      ls >> x >> y >> z;
      s.vertices.emplace_back(x, y, z);
    } else if (tag == "f") {
      std::vector<Index> idx;
      std::string tok;
      while (ls >> tok) idx.push_back(Index(std::stoul(tok.substr(0, tok.find('/'))) - 1));
      for (std::size_t k = 1; k + 1 < idx.size(); ++k) s.faces.push_back({idx[0], idx[k], idx[k + 1]});
    }
  }
  return s;
}

// The cube [0, n]^3 as n^3 unit cubes of six positively oriented tets around their diagonals, vertex
// (x, y, z) at index (z (n + 1) + y) (n + 1) + x; cells cube by cube, no markers.
inline TetArrays tet_grid(int n) {
  const auto vid = [&](int x, int y, int z) { return Index((z * (n + 1) + y) * (n + 1) + x); };
  TetArrays a;
  for (int z = 0; z <= n; ++z)
    for (int y = 0; y <= n; ++y)
      for (int x = 0; x <= n; ++x) a.vertices.emplace_back(x, y, z);
  const int six[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        for (const auto& t : six) {
          Tetrahedron c;
          for (int k = 0; k < 4; ++k) c[k] = vid(x + (t[k] & 1), y + ((t[k] >> 1) & 1), z + ((t[k] >> 2) & 1));
          a.cells.push_back(c);
        }
  return a;
}

}  // namespace gamer::test
