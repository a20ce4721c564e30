#include "gamer/mesh/primitives.h"

#include <cmath>
#include <string>
#include <unordered_map>

#include "gamer/error.h"

namespace gamer {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Splits every triangle into four; midpoints are shared through an edge -> vertex map.
SurfaceArrays subdivide_on_sphere(const SurfaceArrays& in, double radius, const Vec3& center) {
  SurfaceArrays out;
  out.vertices = in.vertices;
  out.faces.reserve(in.faces.size() * 4);
  std::unordered_map<std::uint64_t, Index> midpoint;
  midpoint.reserve(in.faces.size() * 2);
  auto mid = [&](Index a, Index b) {
    const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
    auto [it, inserted] = midpoint.try_emplace(key, static_cast<Index>(out.vertices.size()));
    if (inserted) {
      Vec3 p = 0.5 * (out.vertices[a] + out.vertices[b]) - center;
      out.vertices.push_back(center + radius * p.normalized());
    }
    return it->second;
  };
  for (const Triangle& t : in.faces) {
    const Index ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    out.faces.push_back({t[0], ab, ca});
    out.faces.push_back({t[1], bc, ab});
    out.faces.push_back({t[2], ca, bc});
    out.faces.push_back({ab, bc, ca});
  }
  return out;
}

}  // namespace

SurfaceArrays icosphere(int level, double radius, const Vec3& center) {
  if (level < 0 || level > 10) throw InvalidArgument("icosphere: level must be in [0, 10], got " + std::to_string(level));
  if (!(radius > 0)) throw InvalidArgument("icosphere: radius must be positive, got " + std::to_string(radius));
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  SurfaceArrays m;
  const double raw[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                             {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& p : raw) m.vertices.push_back(center + radius * Vec3(p[0], p[1], p[2]).normalized());
  m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int i = 0; i < level; ++i) m = subdivide_on_sphere(m, radius, center);
  return m;
}

SurfaceArrays box(const Vec3& lo, const Vec3& hi, int n) {
  if (n < 1) throw InvalidArgument("box: subdivisions must be at least 1, got " + std::to_string(n));
  if (!((hi - lo).array() > 0).all()) throw MeshError("box: hi must exceed lo on every axis");
  SurfaceArrays m;
  std::unordered_map<std::uint64_t, Index> index_of;  // lattice point -> vertex (shared by sides)
  auto vertex = [&](int i, int j, int k) {
    const std::uint64_t key = (std::uint64_t(i) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(k);
    auto [it, inserted] = index_of.try_emplace(key, static_cast<Index>(m.vertices.size()));
    if (inserted) {
      Vec3 f(double(i) / n, double(j) / n, double(k) / n);
      m.vertices.push_back(lo + f.cwiseProduct(hi - lo));
    }
    return it->second;
  };
  // Each side: fixed axis a at 0 or n, (u, v) span the other two so that u x v points outward.
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      int u = (a + 1) % 3, v = (a + 2) % 3;
      if (side == 0) std::swap(u, v);
      for (int p = 0; p < n; ++p)
        for (int q = 0; q < n; ++q) {
          auto at = [&](int pp, int qq) {
            int c[3];
            c[a] = side * n;
            c[u] = pp;
            c[v] = qq;
            return vertex(c[0], c[1], c[2]);
          };
          const Index v00 = at(p, q), v10 = at(p + 1, q), v11 = at(p + 1, q + 1), v01 = at(p, q + 1);
          m.faces.push_back({v00, v10, v11});
          m.faces.push_back({v00, v11, v01});
        }
    }
  return m;
}

SurfaceArrays torus(double R, double r, int nu, int nv) {
  if (nu < 3 || nv < 3) throw MeshError("torus: at least 3 segments each way");
  if (!(R > r && r > 0)) throw MeshError("torus: need R > r > 0");
  SurfaceArrays m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
      m.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                              r * std::sin(v));
    }
  auto at = [&](int i, int j) { return static_cast<Index>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

SurfaceArrays grid(int nx, int ny) {
  if (nx < 1 || ny < 1) throw MeshError("grid: at least one square each way");
  SurfaceArrays m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.vertices.emplace_back(double(i) / nx, double(j) / ny, 0.0);
  auto at = [&](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

}  // namespace gamer
