// Winding numbers and region points of nested domains (see gamer/tetrahedralization/region_point.h).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "gamer/error.h"
#include "gamer/tetrahedralization/region_point.h"
#include "gamer/tetrahedralization/tetrahedralize.h"

namespace gamer {

double winding_number(const std::vector<Vec3>& V, const std::vector<Triangle>& F, const Vec3& p) {
  double total = 0;
  for (const Triangle& t : F) {
    const Vec3 a = V[t[0]] - p, b = V[t[1]] - p, c = V[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * M_PI);
}

bool point_inside(const SurfaceArrays& s, const Vec3& p) {
  return std::lround(std::fabs(winding_number(s.vertices, s.faces, p))) % 2 == 1;
}

namespace {

// Distance along the ray o + t d (d unit) to the first face hit with t > tmin; +inf if none
// (Moeller-Trumbore). Used to place candidates only; every candidate is verified by winding numbers.
double first_hit(const std::vector<Domain>& domains, const Vec3& o, const Vec3& d, double tmin) {
  double best = std::numeric_limits<double>::infinity();
  for (const Domain& dom : domains) {
    const auto& V = dom.surface.vertices;
    for (const Triangle& t : dom.surface.faces) {
      const Vec3 e1 = V[t[1]] - V[t[0]], e2 = V[t[2]] - V[t[0]];
      const Vec3 pv = d.cross(e2);
      const double det = e1.dot(pv);
      if (std::fabs(det) < 1e-300) continue;
      const double inv = 1.0 / det;
      const Vec3 tv = o - V[t[0]];
      const double u = tv.dot(pv) * inv;
      if (u < 0 || u > 1) continue;
      const Vec3 qv = tv.cross(e1);
      const double v = d.dot(qv) * inv;
      if (v < 0 || u + v > 1) continue;
      const double dist = e2.dot(qv) * inv;
      if (dist > tmin && dist < best) best = dist;
    }
  }
  return best;
}

}  // namespace

namespace {

// Connected components of the faces (through shared vertex indices).
std::vector<std::vector<Index>> face_components(const SurfaceArrays& s) {
  std::vector<Index> parent(s.vertices.size());
  std::iota(parent.begin(), parent.end(), Index(0));
  const auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Triangle& t : s.faces)
    for (int k = 1; k < 3; ++k) {
      const Index a = find(t[0]), b = find(t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<std::vector<Index>> comps;
  std::vector<Index> id(s.vertices.size(), kInvalidIndex);
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const Index root = find(s.faces[f][0]);
    if (id[root] == kInvalidIndex) {
      id[root] = Index(comps.size());
      comps.emplace_back();
    }
    comps[id[root]].push_back(Index(f));
  }
  return comps;
}

}  // namespace

std::vector<std::vector<Vec3>> find_region_points(const std::vector<Domain>& domains) {
  const std::size_t n = domains.size();
  // nested[d] = domains whose surface lies inside domain d (tested with one vertex not on d).
  std::vector<std::vector<std::size_t>> nested(n);
  for (std::size_t d = 0; d < n; ++d)
    for (std::size_t e = 0; e < n; ++e) {
      if (e == d || domains[e].surface.vertices.empty()) continue;
      const auto& dv = domains[d].surface.vertices;
      for (const Vec3& v : domains[e].surface.vertices) {
        if (std::find(dv.begin(), dv.end(), v) != dv.end()) continue;  // shared vertex: try another
        if (point_inside(domains[d].surface, v)) nested[d].push_back(e);
        break;
      }
    }
  const auto valid = [&](std::size_t d, const Vec3& p) {
    if (!p.allFinite() || !point_inside(domains[d].surface, p)) return false;
    for (std::size_t e : nested[d])
      if (point_inside(domains[e].surface, p)) return false;
    return true;
  };

  std::vector<std::vector<Vec3>> points(n);
  for (std::size_t d = 0; d < n; ++d) {
    const Domain& dom = domains[d];
    const std::string what = std::string(dom.is_hole ? "hole" : "domain") + " " + std::to_string(d) +
                             " (marker " + std::to_string(dom.marker) + ")";
    if (dom.region_point) {
      if (!valid(d, *dom.region_point))
        throw MeshError("region point (" + std::to_string(dom.region_point->x()) + ", " +
                        std::to_string(dom.region_point->y()) + ", " + std::to_string(dom.region_point->z()) +
                        ") of " + what + " lies outside its region (outside its surface or inside a nested domain)");
      points[d].push_back(*dom.region_point);
      continue;
    }
    const auto& V = dom.surface.vertices;
    const auto& F = dom.surface.faces;
    if (F.empty()) throw MeshError(what + " has no faces");
    const std::vector<std::vector<Index>> comps = face_components(dom.surface);
    for (std::size_t ci = 0; ci < comps.size(); ++ci) {
      std::vector<Index> order = comps[ci];
      std::vector<double> area(order.size());
      const auto area_of = [&](Index f) {
        return (V[F[f][1]] - V[F[f][0]]).cross(V[F[f][2]] - V[F[f][0]]).squaredNorm();
      };
      const std::size_t largest = std::min<std::size_t>(order.size(), 8);
      std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(largest), order.end(),
                        [&](Index a, Index b) { return area_of(a) > area_of(b); });
      std::vector<Index> candidates(order.begin(), order.begin() + std::ptrdiff_t(largest));
      for (std::size_t k = 0; k < 24 && order.size() > largest; ++k)
        candidates.push_back(order[largest + (k * (order.size() - largest)) / 24]);
      bool found = false;
      for (std::size_t k = 0; k < candidates.size() && !found; ++k) {
        const Triangle& t = F[candidates[k]];
        const Vec3 c = (V[t[0]] + V[t[1]] + V[t[2]]) / 3.0;
        const Vec3 nrm = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]);
        if (!(nrm.norm() > 0)) continue;
        const double scale = (V[t[1]] - V[t[0]]).norm() + (V[t[2]] - V[t[0]]).norm();
        for (double side : {-1.0, 1.0}) {  // inward first for counter-clockwise surfaces
          const Vec3 dir = side * nrm.normalized();
          const double hit = first_hit(domains, c, dir, 1e-9 * scale);
          if (!std::isfinite(hit)) continue;
          const Vec3 p = c + 0.5 * hit * dir;
          if (valid(d, p)) {
            points[d].push_back(p);
            found = true;
            break;
          }
        }
      }
      // A component may bound only nested domains (e.g. the inner wall of a shell); one point per
      // domain is required, one per component is only tried.
      (void)found;
    }
    if (points[d].empty())
      throw MeshError("no region point found inside " + what +
                      ": the surface may be open, or its region entirely filled by nested domains; give "
                      "region_point explicitly");
  }
  return points;
}

}  // namespace gamer
