// Enclosing box and geodesic sphere around surfaces (see gamer/tetrahedralization/enclosing_domain.h).
#include "gamer/tetrahedralization/enclosing_domain.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "gamer/error.h"

namespace gamer {

double mean_edge_length(const SurfaceArrays& s) {
  std::set<std::pair<Index, Index>> edges;
  double sum = 0;
  for (const auto& f : s.faces)
    for (int k = 0; k < 3; ++k) {
      Index a = f[k], b = f[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      if (edges.insert({a, b}).second) sum += (s.vertices[a] - s.vertices[b]).norm();
    }
  return edges.empty() ? 0.0 : sum / double(edges.size());
}

namespace {
SurfaceArrays make_box(const Vec3& lo, const Vec3& hi, double edge) {
  const double side = edge / 1.138;  // mean of square side, side, diagonal = 1.138 side
  int n[3];
  for (int q = 0; q < 3; ++q) n[q] = std::max(1, int(std::lround((hi[q] - lo[q]) / side)));
  SurfaceArrays s;
  std::map<std::array<int, 3>, Index> id;
  auto vertex = [&](int i, int j, int k) {
    const std::array<int, 3> key{i, j, k};
    auto it = id.find(key);
    if (it != id.end()) return it->second;
    const Index v = Index(s.vertices.size());
    s.vertices.push_back(Vec3(lo.x() + (hi.x() - lo.x()) * i / n[0], lo.y() + (hi.y() - lo.y()) * j / n[1],
                              lo.z() + (hi.z() - lo.z()) * k / n[2]));
    id.emplace(key, v);
    return v;
  };
  // For each axis a and side (0 = low, 1 = high): a grid over axes u = a+1, w = a+2 (cyclic).
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const int u = (a + 1) % 3, w = (a + 2) % 3;
      for (int p = 0; p < n[u]; ++p)
        for (int q = 0; q < n[w]; ++q) {
          auto at = [&](int pu, int qw) {
            int c[3];
            c[a] = side ? n[a] : 0;
            c[u] = pu;
            c[w] = qw;
            return vertex(c[0], c[1], c[2]);
          };
          const Index v00 = at(p, q), v10 = at(p + 1, q), v11 = at(p + 1, q + 1), v01 = at(p, q + 1);
          // (u x w) = +a: counter-clockwise in (u, w) faces +a, i.e. outward on the high side.
          if (side) {
            s.faces.push_back({v00, v10, v11});
            s.faces.push_back({v00, v11, v01});
          } else {
            s.faces.push_back({v00, v11, v10});
            s.faces.push_back({v00, v01, v11});
          }
        }
    }
  return s;
}

SurfaceArrays make_sphere(const Vec3& c, double r, int n) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> ico = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& v : ico) v.normalize();
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                            {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                            {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  SurfaceArrays s;
  // Lattice point of face (A,B,C) with weights (i, j, k), i+j+k = n; key = sorted (vertex, weight).
  std::map<std::vector<std::pair<int, int>>, Index> id;
  auto vertex = [&](const int* f, int i, int j, int k) {
    std::vector<std::pair<int, int>> key;
    if (i) key.push_back({f[0], i});
    if (j) key.push_back({f[1], j});
    if (k) key.push_back({f[2], k});
    std::sort(key.begin(), key.end());
    auto it = id.find(key);
    if (it != id.end()) return it->second;
    const Vec3 p = (i * ico[f[0]] + j * ico[f[1]] + k * ico[f[2]]).normalized();
    const Index v = Index(s.vertices.size());
    s.vertices.push_back(c + r * p);
    id.emplace(key, v);
    return v;
  };
  for (const auto& f : faces) {
    // Rows: j from 0..n (towards B), i decreasing; standard subdivision keeping A->B->C winding.
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n - j; ++k) {
        const int i = n - j - k;
        const Index a = vertex(f, i, j, k), b = vertex(f, i - 1, j + 1, k), cc = vertex(f, i - 1, j, k + 1);
        s.faces.push_back({a, b, cc});
        if (k + j + 1 < n) {
          const Index d = vertex(f, i - 2, j + 1, k + 1);
          s.faces.push_back({b, d, cc});
        }
      }
  }
  return s;
}
}  // namespace

SurfaceArrays enclosing_domain(const std::vector<SurfaceArrays>& surfaces, const EnclosingDomainOptions& o,
                               EnclosingDomainStats* stats) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::size_t nv = 0;
  double edge_sum = 0;
  std::size_t edge_weight = 0;
  for (const auto& s : surfaces) {
    for (const auto& v : s.vertices) {
      if (!v.allFinite()) throw MeshError("enclosing_domain: a vertex is not finite");
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    nv += s.vertices.size();
    if (!s.faces.empty()) {
      edge_sum += mean_edge_length(s) * double(s.faces.size());
      edge_weight += s.faces.size();
    }
  }
  if (nv == 0) throw MeshError("enclosing_domain: the surfaces have no vertices");
  if (!(o.margin >= 0) || !std::isfinite(o.margin)) throw InvalidArgument("enclosing_domain: margin must be >= 0, got " + std::to_string(o.margin));
  double edge = o.edge_length;
  if (edge == 0 && edge_weight) edge = edge_sum / double(edge_weight);
  // Surfaces collapsed to one point (zero volume and zero size, e.g. an object scaled to 0): no size
  // to derive an edge length or a relative margin from; say so rather than "give an edge length".
  if (edge == 0 && edge_weight && lo == hi)
    throw MeshError("enclosing_domain: the surfaces have no size (all their vertices are at (" + std::to_string(lo.x()) +
                    ", " + std::to_string(lo.y()) + ", " + std::to_string(lo.z()) +
                    ")), so there is nothing to enclose; check their vertices (in Blender, an object scaled to 0: "
                    "see its Scale), or give edge_length > 0 and an absolute margin (relative=False) to box the point");
  if (!(edge > 0) || !std::isfinite(edge))
    throw InvalidArgument("enclosing_domain: edge_length must be positive (or surfaces with faces to derive it from)");
  const Vec3 size = hi - lo;
  const double margin = o.relative ? o.margin * size.maxCoeff() : o.margin;
  SurfaceArrays out;
  Vec3 centre = 0.5 * (lo + hi);
  double radius = 0;
  if (o.shape == EnclosingShape::kBox) {
    Vec3 blo = lo - Vec3::Constant(margin), bhi = hi + Vec3::Constant(margin);
    for (int q = 0; q < 3; ++q)
      if (bhi[q] - blo[q] <= 0) {  // flat input and no margin
        blo[q] -= edge / 2;
        bhi[q] += edge / 2;
      }
    out = make_box(blo, bhi, edge);
    lo = blo;
    hi = bhi;
  } else {
    for (const auto& s : surfaces)
      for (const auto& v : s.vertices) radius = std::max(radius, (v - centre).norm());
    // The inscribed polyhedron lies inside the sphere by up to the sagitta: add it so no vertex of
    // the enclosed surfaces is outside the triangulated sphere.
    radius += margin;
    if (radius <= 0) radius = edge;
    const double sag = edge * edge / (8 * radius);
    radius += sag;
    // Projected geodesic edges are ~1.2 x the chord subdivision's: try the frequencies around that
    // estimate and keep the one whose mean edge is closest to the target.
    const double ico_edge = 1.0515 * radius;
    int n0 = std::max(1, int(std::lround(ico_edge / (1.2 * edge))));
    {
      const double m0 = mean_edge_length(make_sphere(centre, radius, n0));
      n0 = std::max(1, int(std::lround(n0 * m0 / edge)));
    }
    double best = std::numeric_limits<double>::infinity();
    for (int n = std::max(1, n0 - 1); n <= n0 + 1; ++n) {
      SurfaceArrays cand = make_sphere(centre, radius, n);
      const double err = std::abs(mean_edge_length(cand) - edge);
      if (err < best) {
        best = err;
        out.vertices.swap(cand.vertices);
        out.faces.swap(cand.faces);
      }
    }
    lo = centre - Vec3::Constant(radius);
    hi = centre + Vec3::Constant(radius);
  }
  out.markers.assign(out.faces.size(), o.marker);
  if (stats) {
    stats->lo = lo;
    stats->hi = hi;
    stats->centre = centre;
    stats->radius = radius;
    stats->margin = margin;
    stats->edge_length = edge;
    stats->mean_edge = mean_edge_length(out);
    stats->vertices = out.vertices.size();
    stats->faces = out.faces.size();
  }
  return out;
}

}  // namespace gamer
