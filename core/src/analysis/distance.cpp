// Point-to-triangle distance, BVH queries and Hausdorff / RMS distances (distance.h).
#include "gamer/analysis/distance.h"

#include <cmath>
#include <string>

#include "gamer/error.h"

namespace gamer {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the vertices, then of the edges, else the interior (barycentric).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (!(denom > 0)) {
    // Degenerate triangle: nearest of its three edges.
    auto seg = [&](const Vec3& s, const Vec3& t) {
      const Vec3 st = t - s;
      const double l2 = st.squaredNorm();
      const double u = l2 > 0 ? std::clamp((p - s).dot(st) / l2, 0.0, 1.0) : 0.0;
      return Vec3(s + u * st);
    };
    Vec3 best = seg(a, b);
    for (const Vec3& q : {seg(b, c), seg(c, a)})
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    return best;
  }
  const double v = vb / denom, w = vc / denom;
  return a + v * ab + w * ac;
}

namespace {
void check_surface(const SurfaceArrays& s, const char* name) {
  if (s.faces.empty()) throw MeshError(std::string("surface_distance: surface ") + name + " has no faces");
  for (std::size_t f = 0; f < s.faces.size(); ++f)
    for (Index v : s.faces[f])
      if (v >= s.vertices.size())
        throw MeshError(std::string("surface_distance: surface ") + name + " face " + std::to_string(f) +
                        " uses vertex " + std::to_string(v) + " but there are only " +
                        std::to_string(s.vertices.size()) + " vertices");
}

std::vector<Vec3> samples(const SurfaceArrays& s, int order) {
  std::vector<Vec3> out;
  std::vector<std::uint8_t> used(s.vertices.size(), 0);
  for (const auto& f : s.faces)
    for (Index v : f) used[v] = 1;
  for (std::size_t v = 0; v < s.vertices.size(); ++v)
    if (used[v]) out.push_back(s.vertices[v]);
  if (order <= 0) return out;
  out.reserve(out.size() + s.faces.size() * static_cast<std::size_t>(order * order));
  const double n = order;
  for (const auto& f : s.faces) {
    const Vec3 &a = s.vertices[f[0]], &b = s.vertices[f[1]], &c = s.vertices[f[2]];
    for (int i = 0; i < order; ++i)
      for (int j = 0; i + j < order; ++j) {
        // Centroids of the upward sub-triangles, then of the downward ones.
        double u = (i + 1.0 / 3) / n, v = (j + 1.0 / 3) / n;
        out.push_back(a + u * (b - a) + v * (c - a));
        if (i + j < order - 1) {
          u = (i + 2.0 / 3) / n;
          v = (j + 2.0 / 3) / n;
          out.push_back(a + u * (b - a) + v * (c - a));
        }
      }
  }
  return out;
}

Aabb bounds(const SurfaceArrays& s) {
  Aabb b;
  for (const auto& f : s.faces)
    for (Index v : f) b.expand(s.vertices[v]);
  return b;
}
}  // namespace

SurfaceDistanceIndex::SurfaceDistanceIndex(const SurfaceArrays& surface)
    : vertices_(surface.vertices), faces_(surface.faces) {
  check_surface(surface, "B");
  LargeVector<Aabb> boxes(faces_.size());
  for (std::size_t f = 0; f < faces_.size(); ++f)
    for (Index v : faces_[f]) boxes[f].expand(vertices_[v]);
  bvh_.build(boxes);
}

double SurfaceDistanceIndex::distance(const Vec3& p, Vec3* closest, Index* face) const {
  const auto [f, d2] = bvh_.nearest(p, [&](Index k, double) {
    const Triangle& t = faces_[k];
    return (closest_point_on_triangle(p, vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]) - p).squaredNorm();
  });
  if (closest) {
    const Triangle& t = faces_[f];
    *closest = closest_point_on_triangle(p, vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]);
  }
  if (face) *face = f;
  return std::sqrt(d2);
}

OneSidedDistance one_sided_distance(const SurfaceArrays& a, const SurfaceArrays& b, const DistanceOptions& o) {
  check_surface(a, "A");
  if (o.face_sample_order < 0) throw InvalidArgument("surface_distance: face_sample_order must be >= 0, got " + std::to_string(o.face_sample_order));
  const SurfaceDistanceIndex index(b);
  const std::vector<Vec3> pts = samples(a, o.face_sample_order);
  std::vector<double> d(pts.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(pts.size());
#pragma omp parallel for schedule(dynamic, 1024)
  for (std::ptrdiff_t i = 0; i < n; ++i) d[i] = index.distance(pts[i]);
  OneSidedDistance r;
  r.samples = pts.size();
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    sum += d[i];
    sum2 += d[i] * d[i];
    if (d[i] > r.max || i == 0) {
      r.max = d[i];
      r.worst_point = pts[i];
    }
  }
  r.mean = sum / double(d.size());
  r.rms = std::sqrt(sum2 / double(d.size()));
  return r;
}

SurfaceDistance surface_distance(const SurfaceArrays& a, const SurfaceArrays& b, const DistanceOptions& o) {
  SurfaceDistance r;
  r.a_to_b = one_sided_distance(a, b, o);
  r.b_to_a = one_sided_distance(b, a, o);
  r.hausdorff = std::max(r.a_to_b.max, r.b_to_a.max);
  const double na = double(r.a_to_b.samples), nb = double(r.b_to_a.samples);
  r.rms = std::sqrt((na * r.a_to_b.rms * r.a_to_b.rms + nb * r.b_to_a.rms * r.b_to_a.rms) / (na + nb));
  Aabb box = bounds(a);
  box.expand(bounds(b));
  r.diagonal = (box.hi - box.lo).norm();
  if (r.diagonal > 0) {
    r.relative_hausdorff = r.hausdorff / r.diagonal;
    r.relative_rms = r.rms / r.diagonal;
  }
  return r;
}

SurfaceDistance surface_distance(const SurfaceMesh& a, const SurfaceMesh& b, const DistanceOptions& o) {
  return surface_distance(to_arrays(a), to_arrays(b), o);
}

}  // namespace gamer
