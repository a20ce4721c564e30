// Exact triangle intersection tests and the BVH-accelerated self-intersection check (intersections.h).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include <omp.h>

#include "gamer/analysis/bvh.h"
#include "gamer/analysis/distance.h"
#include "gamer/analysis/intersections.h"
#include "gamer/error.h"

namespace gamer {

using predicates::orient2d;
using predicates::orient3d;
using predicates::triangle_degenerate;

namespace {

// Coordinate axes (i, j) of a projection in which triangle pqr is not degenerate, and the sign of
// its orientation there; returns false for a degenerate triangle.
bool projection(const Vec3& p, const Vec3& q, const Vec3& r, int& i, int& j, int& o) {
  const Vec3 n = (q - p).cross(r - p).cwiseAbs();
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return n[a] > n[b]; });
  for (int drop : order) {
    i = (drop + 1) % 3;
    j = (drop + 2) % 3;
    o = orient2d(p[i], p[j], q[i], q[j], r[i], r[j]);
    if (o != 0) return true;
  }
  return false;
}

inline int o2(const Vec3& a, const Vec3& b, const Vec3& c, int i, int j) {
  return orient2d(a[i], a[j], b[i], b[j], c[i], c[j]);
}

// c lies on the closed segment ab, given that a, b, c are collinear.
inline bool between(const Vec3& a, const Vec3& b, const Vec3& c, int i, int j) {
  return std::min(a[i], b[i]) <= c[i] && c[i] <= std::max(a[i], b[i]) && std::min(a[j], b[j]) <= c[j] &&
         c[j] <= std::max(a[j], b[j]);
}

// Closed segments ab and cd, in projection (i, j).
bool segments_meet_2d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int i, int j) {
  const int d1 = o2(c, d, a, i, j), d2 = o2(c, d, b, i, j);
  const int d3 = o2(a, b, c, i, j), d4 = o2(a, b, d, i, j);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && between(c, d, a, i, j)) return true;
  if (d2 == 0 && between(c, d, b, i, j)) return true;
  if (d3 == 0 && between(a, b, c, i, j)) return true;
  if (d4 == 0 && between(a, b, d, i, j)) return true;
  return false;
}

// x in the closed triangle pqr of orientation o (non-zero) in projection (i, j).
inline bool inside_2d(const Vec3& x, const Vec3& p, const Vec3& q, const Vec3& r, int i, int j, int o) {
  return o2(p, q, x, i, j) * o >= 0 && o2(q, r, x, i, j) * o >= 0 && o2(r, p, x, i, j) * o >= 0;
}

bool coplanar_segment_triangle(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q, const Vec3& r) {
  int i, j, o;
  if (!projection(p, q, r, i, j, o)) return false;
  if (inside_2d(a, p, q, r, i, j, o) || inside_2d(b, p, q, r, i, j, o)) return true;
  return segments_meet_2d(a, b, p, q, i, j) || segments_meet_2d(a, b, q, r, i, j) ||
         segments_meet_2d(a, b, r, p, i, j);
}

// Segment test when the plane signs of a and b are already known.
bool segment_triangle_signed(const Vec3& a, const Vec3& b, int sa, int sb, const Vec3& p, const Vec3& q,
                             const Vec3& r) {
  if (sa == sb && sa != 0) return false;
  if (sa == 0 && sb == 0) return coplanar_segment_triangle(a, b, p, q, r);
  // The segment meets the plane in one point; it lies in the closed triangle iff the line ab passes
  // on the same side of all three edges (zeros allowed).
  const int s1 = orient3d(a, b, p, q), s2 = orient3d(a, b, q, r), s3 = orient3d(a, b, r, p);
  const bool pos = s1 > 0 || s2 > 0 || s3 > 0, neg = s1 < 0 || s2 < 0 || s3 < 0;
  return !(pos && neg);
}

// Two non-degenerate triangles, nothing shared.
bool triangles_meet(const Vec3* t, const Vec3* u) {
  int su[3], st[3];
  for (int k = 0; k < 3; ++k) su[k] = orient3d(t[0], t[1], t[2], u[k]);
  if ((su[0] > 0 && su[1] > 0 && su[2] > 0) || (su[0] < 0 && su[1] < 0 && su[2] < 0)) return false;
  for (int k = 0; k < 3; ++k) st[k] = orient3d(u[0], u[1], u[2], t[k]);
  if ((st[0] > 0 && st[1] > 0 && st[2] > 0) || (st[0] < 0 && st[1] < 0 && st[2] < 0)) return false;
  for (int k = 0; k < 3; ++k) {
    const int l = (k + 1) % 3;
    if (segment_triangle_signed(u[k], u[l], su[k], su[l], t[0], t[1], t[2])) return true;
    if (segment_triangle_signed(t[k], t[l], st[k], st[l], u[0], u[1], u[2])) return true;
  }
  return false;
}

// The rules for faces that share vertex names (see intersections.h). fa, fb: vertex names of two
// non-degenerate faces.
bool faces_meet(const Vec3* t, const Triangle& fa, const Vec3* u, const Triangle& fb) {
  int shared = 0, ia = -1, ib = -1;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      if (fa[x] == fb[y]) {
        ++shared;
        ia = x;
        ib = y;
      }
  if (shared == 0) return triangles_meet(t, u);
  if (shared == 3) return true;
  if (shared == 1) {
    // Edges opposite the shared vertex.
    const Vec3 &a = t[(ia + 1) % 3], &b = t[(ia + 2) % 3];
    const Vec3 &c = u[(ib + 1) % 3], &d = u[(ib + 2) % 3];
    return segment_triangle_signed(a, b, orient3d(u[0], u[1], u[2], a), orient3d(u[0], u[1], u[2], b), u[0], u[1], u[2]) ||
           segment_triangle_signed(c, d, orient3d(t[0], t[1], t[2], c), orient3d(t[0], t[1], t[2], d), t[0], t[1], t[2]);
  }
  // Shared edge: find the corner of each face not on it.
  int oa = 0, ob = 0;
  for (int x = 0; x < 3; ++x) {
    if (fa[x] != fb[0] && fa[x] != fb[1] && fa[x] != fb[2]) oa = x;
    if (fb[x] != fa[0] && fb[x] != fa[1] && fb[x] != fa[2]) ob = x;
  }
  const Vec3 &e0 = t[(oa + 1) % 3], &e1 = t[(oa + 2) % 3], &a = t[oa], &b = u[ob];
  if (orient3d(e0, e1, a, b) != 0) return false;
  int i, j, o;
  if (!projection(e0, e1, a, i, j, o)) return false;
  const int ob2 = o2(e0, e1, b, i, j);
  return ob2 == o;
}

bool faces_intersect(const std::vector<Vec3>& V, const Triangle& fa, const Triangle& fb) {
  const Vec3 t[3] = {V[fa[0]], V[fa[1]], V[fa[2]]};
  const Vec3 u[3] = {V[fb[0]], V[fb[1]], V[fb[2]]};
  return faces_meet(t, fa, u, fb);
}

// Floating-point pre-check of triangle_degenerate: a cross product of the edge vectors far above its
// rounding error (about 1e-15 |u| |w| per component, the subtractions included) is not zero exactly.
bool clearly_not_degenerate(const std::array<Vec3, 3>& t) {
  const Vec3 u = t[1] - t[0], w = t[2] - t[0];
  return u.cross(w).cwiseAbs().maxCoeff() > 1e-10 * u.cwiseAbs().maxCoeff() * w.cwiseAbs().maxCoeff();
}

Aabb face_box(const std::vector<Vec3>& V, const Triangle& f) {
  Aabb b;
  for (Index v : f) b.expand(V[v]);
  return b;
}

void check_indices(const SurfaceArrays& a) {
  for (std::size_t f = 0; f < a.faces.size(); ++f)
    for (Index v : a.faces[f])
      if (v >= a.vertices.size())
        throw MeshError("self_intersections: face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                        " but there are only " + std::to_string(a.vertices.size()) + " vertices");
}

// A vertex of one face, not shared with the other, closer than tol (tol2 = tol^2) to the other face.
bool nearly_coincident(const std::vector<Vec3>& V, const Triangle& fa, const Triangle& fb, double tol2) {
  for (int side = 0; side < 2; ++side) {
    const Triangle& t = side ? fb : fa;
    const Triangle& o = side ? fa : fb;
    const Vec3 n = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]);
    const double nn = n.squaredNorm();
    for (int c = 0; c < 3; ++c) {
      const Index v = o[c];
      if (v == t[0] || v == t[1] || v == t[2]) continue;
      const double h = n.dot(V[v] - V[t[0]]);
      if (h * h >= tol2 * nn) continue;  // farther than tol from the plane
      if ((closest_point_on_triangle(V[v], V[t[0]], V[t[1]], V[t[2]]) - V[v]).squaredNorm() < tol2) return true;
    }
  }
  return false;
}

}  // namespace

bool predicates::segment_intersects_triangle(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q,
                                             const Vec3& r) {
  if (triangle_degenerate(p, q, r)) return false;
  return segment_triangle_signed(a, b, orient3d(p, q, r, a), orient3d(p, q, r, b), p, q, r);
}

bool predicates::triangles_intersect(const std::array<Vec3, 3>& t, const std::array<Vec3, 3>& u) {
  if (triangle_degenerate(t[0], t[1], t[2]) || triangle_degenerate(u[0], u[1], u[2])) return false;
  return triangles_meet(t.data(), u.data());
}

bool predicates::faces_intersect(const std::array<Vec3, 3>& t, const Triangle& t_names, const std::array<Vec3, 3>& u,
                                 const Triangle& u_names) {
  if (!clearly_not_degenerate(t) && triangle_degenerate(t[0], t[1], t[2])) return false;
  if (!clearly_not_degenerate(u) && triangle_degenerate(u[0], u[1], u[2])) return false;
  return faces_meet(t.data(), t_names, u.data(), u_names);
}

bool predicates::triangle_degenerate(const Vec3& p, const Vec3& q, const Vec3& r) {
  int i, j, o;
  return !projection(p, q, r, i, j, o);
}

std::vector<FacePair> intersecting_face_pairs(const SurfaceArrays& arrays, const SelfIntersectionOptions& options) {
  check_indices(arrays);
  const auto& V = arrays.vertices;
  const auto& F = arrays.faces;
  const std::size_t n = F.size();
  const double tol = options.tolerance, tol2 = tol * tol;
  LargeVector<Aabb> boxes(n);
  std::vector<std::uint8_t> degenerate(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t f = 0; f < static_cast<std::ptrdiff_t>(n); ++f) {
    boxes[f] = face_box(V, F[f]);
    if (tol > 0) {
      boxes[f].lo -= Vec3::Constant(tol);
      boxes[f].hi += Vec3::Constant(tol);
    }
    degenerate[f] = triangle_degenerate(V[F[f][0]], V[F[f][1]], V[F[f][2]]);
  }
  if (options.progress && !options.progress(0.1, "self-intersections: spatial index")) throw Cancelled();
  const Bvh bvh(boxes);

  std::vector<std::vector<FacePair>> found(static_cast<std::size_t>(omp_get_max_threads()));
  std::atomic<bool> cancelled{false};
  const std::ptrdiff_t chunk = 4096;
  // With max_pairs, faces are processed in blocks in order; once a block completes, every pair (f, g)
  // with f before the block's end is known, so stopping there keeps the first max_pairs exact.
  const std::ptrdiff_t total = static_cast<std::ptrdiff_t>(n);
  const std::ptrdiff_t block = options.max_pairs ? chunk * static_cast<std::ptrdiff_t>(found.size()) : total;
  for (std::ptrdiff_t b0 = 0; b0 < total; b0 += block) {
    const std::ptrdiff_t b1 = std::min(b0 + block, total);
#pragma omp parallel
    {
      auto& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 1)
      for (std::ptrdiff_t c0 = b0; c0 < b1; c0 += chunk) {
        if (cancelled.load(std::memory_order_relaxed)) continue;
        const std::ptrdiff_t c1 = std::min<std::ptrdiff_t>(c0 + chunk, b1);
        for (std::ptrdiff_t f = c0; f < c1; ++f) {
          if (degenerate[f]) continue;
          bvh.for_each_overlap(boxes[f], [&](Index g) {
            if (g <= static_cast<Index>(f) || degenerate[g]) return;
            const bool hit = faces_intersect(V, F[f], F[g]);
            if (hit || (tol > 0 && nearly_coincident(V, F[f], F[g], tol2)))
              mine.push_back(FacePair{static_cast<Index>(f), g, hit});
          });
        }
        if (options.progress && omp_get_thread_num() == 0 &&
            !options.progress(0.1 + 0.9 * double(c1) / double(n), "self-intersections: testing faces"))
          cancelled = true;
      }
    }
    if (cancelled) throw Cancelled();
    if (options.max_pairs) {
      std::size_t count = 0;
      for (const auto& v : found) count += v.size();
      if (count >= options.max_pairs) break;
    }
  }
  std::vector<FacePair> out;
  for (auto& v : found) out.insert(out.end(), v.begin(), v.end());
  std::sort(out.begin(), out.end(),
            [](const FacePair& p, const FacePair& q) { return p.f != q.f ? p.f < q.f : p.g < q.g; });
  if (options.max_pairs && out.size() > options.max_pairs) out.resize(options.max_pairs);
  return out;
}

std::vector<std::pair<Index, Index>> self_intersections(const SurfaceArrays& arrays,
                                                         const SelfIntersectionOptions& options) {
  const std::vector<FacePair> pairs = intersecting_face_pairs(arrays, options);
  std::vector<std::pair<Index, Index>> out;
  out.reserve(pairs.size());
  for (const FacePair& p : pairs) out.emplace_back(p.f, p.g);
  return out;
}

std::vector<std::pair<Index, Index>> self_intersections_brute_force(const SurfaceArrays& arrays) {
  check_indices(arrays);
  const auto& V = arrays.vertices;
  const auto& F = arrays.faces;
  std::vector<std::pair<Index, Index>> out;
  std::vector<std::uint8_t> degenerate(F.size());
  LargeVector<Aabb> boxes(F.size());
  for (std::size_t f = 0; f < F.size(); ++f) {
    degenerate[f] = triangle_degenerate(V[F[f][0]], V[F[f][1]], V[F[f][2]]);
    boxes[f] = face_box(V, F[f]);
  }
  for (std::size_t f = 0; f < F.size(); ++f) {
    if (degenerate[f]) continue;
    for (std::size_t g = f + 1; g < F.size(); ++g)
      if (!degenerate[g] && boxes[f].overlaps(boxes[g]) && faces_intersect(V, F[f], F[g]))
        out.emplace_back(static_cast<Index>(f), static_cast<Index>(g));
  }
  return out;
}

std::vector<std::pair<FaceId, FaceId>> self_intersections(const SurfaceMesh& mesh,
                                                           const SelfIntersectionOptions& options) {
  std::vector<FaceId> face_of_row;
  face_of_row.reserve(mesh.size<2>());
  mesh.for_each<2>([&](FaceId f) { face_of_row.push_back(f); });
  const auto rows = self_intersections(to_arrays(mesh), options);
  std::vector<std::pair<FaceId, FaceId>> out;
  out.reserve(rows.size());
  for (const auto& [a, b] : rows) out.emplace_back(face_of_row[a], face_of_row[b]);
  return out;
}

std::vector<Index> faces_in_pairs(const std::vector<std::pair<Index, Index>>& pairs) {
  std::vector<Index> out;
  out.reserve(2 * pairs.size());
  for (const auto& [a, b] : pairs) {
    out.push_back(a);
    out.push_back(b);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace gamer
