#include "gamer/mesh/polygon_triangulation.h"

#include <algorithm>
#include <limits>

namespace gamer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double angle_between_units(const Vec3& a, const Vec3& b) { return std::acos(std::clamp(a.dot(b), -1.0, 1.0)); }

// Cosine of the smallest angle (opposite the shortest side, law of cosines): a decreasing
// function of the smallest angle, one square root instead of three atan2.
double cos_min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = (b - c).squaredNorm(), lb = (c - a).squaredNorm(), lc = (a - b).squaredNorm();
  double s, u, w;  // shortest, the other two
  if (la <= lb && la <= lc) s = la, u = lb, w = lc;
  else if (lb <= lc) s = lb, u = la, w = lc;
  else s = lc, u = la, w = lb;
  return (u + w - s) / (2.0 * std::sqrt(u * w));
}

double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto ang = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    const Vec3 u = q - p, w = r - p;
    return std::atan2(u.cross(w).norm(), u.dot(w));
  };
  return std::min({ang(a, b, c), ang(b, c, a), ang(c, a, b)});
}

}  // namespace

PolygonTriangulation triangulate_polygon(const PolygonInput& in, const PolygonTriangulationOptions& opt,
                                         PolygonTriangulationScratch* scratch) {
  PolygonTriangulation out;
  const int n = static_cast<int>(in.points.size());
  if (n < 3) return out;
  const bool has_edge_normals = static_cast<int>(in.edge_normals.size()) == n;
  const bool has_reference = in.reference_normal.squaredNorm() > 0;
  const bool dihedral = opt.objective == TriangulationObjective::min_dihedral;

  PolygonTriangulationScratch local;
  PolygonTriangulationScratch& s = scratch ? *scratch : local;
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  auto at = [n](int i, int j) { return static_cast<std::size_t>(i) * n + j; };
  auto reset = [&] {
    s.primary.assign(nn, kInf);
    s.secondary.assign(nn, kInf);
    s.apex.assign(nn, -1);
    if (dihedral) s.normal.assign(nn, Vec3::Zero());
    for (int i = 0; i + 1 < n; ++i) {
      s.primary[at(i, i + 1)] = -kInf;  // an edge: neutral element of max
      s.secondary[at(i, i + 1)] = 0;
    }
  };
  reset();

  const std::vector<Vec3>& p = in.points;
  // The dynamic programme over sub-polygons (i, j); check_chords: ask in.chord_allowed of each chord.
  auto solve = [&](bool check_chords) {
    for (int len = 2; len < n; ++len) {
      for (int i = 0; i + len < n; ++i) {
        const int j = i + len;
        const bool closing = (i == 0 && j == n - 1);
        if (!closing && check_chords && !in.chord_allowed(i, j)) continue;
        double best_p = kInf, best_s = kInf;
        int best_m = -1;
        Vec3 best_normal = Vec3::Zero();
        for (int m = i + 1; m < j; ++m) {
          const double pl = s.primary[at(i, m)], pr = s.primary[at(m, j)];
          if (pl == kInf || pr == kInf) continue;
          const Vec3 area = (p[m] - p[i]).cross(p[j] - p[i]);
          const double a2 = area.norm();
          const double longest =
              std::max({(p[m] - p[i]).squaredNorm(), (p[j] - p[m]).squaredNorm(), (p[j] - p[i]).squaredNorm()});
          if (!(a2 > opt.degenerate_ratio * longest)) continue;
          const Vec3 nrm = area / a2;
          if (has_reference && !(nrm.dot(in.reference_normal) > opt.min_reference_dot)) continue;
          if (has_edge_normals) {
            if (m == i + 1 && !(nrm.dot(in.edge_normals[i]) > opt.min_edge_dot)) continue;
            if (j == m + 1 && !(nrm.dot(in.edge_normals[m]) > opt.min_edge_dot)) continue;
            if (closing && !(nrm.dot(in.edge_normals[n - 1]) > opt.min_edge_dot)) continue;
          }
          if (in.triangle_allowed && !in.triangle_allowed(i, m, j)) continue;
          double cand_p, cand_s;
          if (dihedral) {
            double d = std::max(pl, pr);
            if (m > i + 1) d = std::max(d, angle_between_units(nrm, s.normal[at(i, m)]));
            else if (has_edge_normals) d = std::max(d, angle_between_units(nrm, in.edge_normals[i]));
            if (j > m + 1) d = std::max(d, angle_between_units(nrm, s.normal[at(m, j)]));
            else if (has_edge_normals) d = std::max(d, angle_between_units(nrm, in.edge_normals[m]));
            if (closing && has_edge_normals) d = std::max(d, angle_between_units(nrm, in.edge_normals[n - 1]));
            cand_p = d;
            cand_s = s.secondary[at(i, m)] + s.secondary[at(m, j)] + 0.5 * a2;
          } else {
            const double cm = cos_min_angle(p[i], p[m], p[j]);  // maximise the angle = minimise its cosine
            cand_p = std::max({pl, pr, cm});
            cand_s = s.secondary[at(i, m)] + s.secondary[at(m, j)] + cm;
          }
          constexpr double tol = 1e-12;
          if (cand_p < best_p - tol || (cand_p <= best_p + tol && cand_s < best_s)) {
            best_p = cand_p;
            best_s = cand_s;
            best_m = m;
            best_normal = nrm;
          }
        }
        if (best_m < 0) continue;
        s.primary[at(i, j)] = best_p;
        s.secondary[at(i, j)] = best_s;
        s.apex[at(i, j)] = best_m;
        if (dihedral) s.normal[at(i, j)] = best_normal;
      }
    }
  };
  // The triangles (i, m, j) of the chosen triangulation, each with the chord (i, j) it hangs from.
  auto chosen = [&] {
    std::vector<std::array<int, 3>> triangles;
    std::vector<std::array<int, 2>> stack{{0, n - 1}};
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      if (j - i < 2) continue;
      const int m = s.apex[at(i, j)];
      triangles.push_back({i, m, j});
      stack.push_back({i, m});
      stack.push_back({m, j});
    }
    return triangles;
  };
  // A chord that is not allowed (in vertex removal: the two corners are joined by an edge outside
  // the hole) is rare and asking costs a lookup per chord, so the programme runs without asking
  // first and again, asking, only when its best triangulation uses a chord that is not allowed.
  // Forbidding chords can only make other triangulations worse, so a best one that needs none of
  // them stays best.
  solve(false);
  if (in.chord_allowed && s.apex[at(0, n - 1)] >= 0) {
    bool forbidden = false;
    for (const auto& [i, m, j] : chosen())
      forbidden = forbidden || (!(i == 0 && j == n - 1) && !in.chord_allowed(i, j));
    if (forbidden) {
      reset();
      solve(true);
    }
  }
  if (s.apex[at(0, n - 1)] < 0) return out;

  out.ok = true;
  out.triangles = chosen();
  out.min_angle = kInf;
  for (const auto& [i, m, j] : out.triangles) out.min_angle = std::min(out.min_angle, triangle_min_angle(p[i], p[m], p[j]));
  if (dihedral) out.max_dihedral = s.primary[at(0, n - 1)];
  return out;
}

}  // namespace gamer
