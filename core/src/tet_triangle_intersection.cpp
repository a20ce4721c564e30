// Exact triangle intersection tests and the grid search for intersecting faces (see
// gamer/triangle_intersection.h for the references).
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <mutex>

#include "gamer/triangle_intersection.h"

// Shewchuk's exact predicates as compiled into libtet (C++ linkage there). exactinit() sets the
// splitter and epsilon they use; TetGen calls it itself on every run with the same constants.
double orient3dexact(double* pa, double* pb, double* pc, double* pd);
double orient2dexact(double* pa, double* pb, double* pc);
void exactinit(int, int, int, double, double, double);

namespace gamer {
namespace {

void init_exact() {
  static std::once_flag once;
  std::call_once(once, [] { exactinit(0, 0, 0, 1.0, 1.0, 1.0); });
}

constexpr double kEps = 1.1102230246251565e-16;  // 2^-53
constexpr double kO3dErrBound = (7.0 + 56.0 * kEps) * kEps;
constexpr double kO2dErrBound = (3.0 + 16.0 * kEps) * kEps;

int sign_of(double x) { return (x > 0) - (x < 0); }

}  // namespace

int orient3d_sign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Shewchuk's orient3d(a,b,c,d) = det[a-d, b-d, c-d] = -det[b-a, c-a, d-a].
  const double adx = a.x() - d.x(), bdx = b.x() - d.x(), cdx = c.x() - d.x();
  const double ady = a.y() - d.y(), bdy = b.y() - d.y(), cdy = c.y() - d.y();
  const double adz = a.z() - d.z(), bdz = b.z() - d.z(), cdz = c.z() - d.z();
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
  if (std::fabs(det) > kO3dErrBound * permanent) return -sign_of(det);
  init_exact();
  double pa[3] = {a.x(), a.y(), a.z()}, pb[3] = {b.x(), b.y(), b.z()};
  double pc[3] = {c.x(), c.y(), c.z()}, pd[3] = {d.x(), d.y(), d.z()};
  return -sign_of(orient3dexact(pa, pb, pc, pd));
}

int orient2d_sign(const double* a, const double* b, const double* c) {
  const double detleft = (a[0] - c[0]) * (b[1] - c[1]);
  const double detright = (a[1] - c[1]) * (b[0] - c[0]);
  const double det = detleft - detright;
  const double detsum = std::fabs(detleft) + std::fabs(detright);
  if (std::fabs(det) > kO2dErrBound * detsum) return sign_of(det);
  init_exact();
  double pa[2] = {a[0], a[1]}, pb[2] = {b[0], b[1]}, pc[2] = {c[0], c[1]};
  return sign_of(orient2dexact(pa, pb, pc));
}

namespace {

// Axis dropped when projecting a plane to 2D: the largest component of the normal of abc.
int dominant_axis(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).cwiseAbs();
  if (n.x() >= n.y() && n.x() >= n.z()) return 0;
  return n.y() >= n.z() ? 1 : 2;
}

struct P2 {
  double v[2];
};
P2 project(const Vec3& p, int drop) {
  const int i = drop == 0 ? 1 : 0, j = drop == 2 ? 1 : 2;
  return P2{{p[i], p[j]}};
}

// Point r on the closed segment pq, given that p, q, r are collinear.
bool on_segment_2d(const P2& p, const P2& q, const P2& r) {
  return std::min(p.v[0], q.v[0]) <= r.v[0] && r.v[0] <= std::max(p.v[0], q.v[0]) &&
         std::min(p.v[1], q.v[1]) <= r.v[1] && r.v[1] <= std::max(p.v[1], q.v[1]);
}

bool segments_intersect_2d(const P2& p, const P2& q, const P2& a, const P2& b) {
  const int d1 = orient2d_sign(p.v, q.v, a.v), d2 = orient2d_sign(p.v, q.v, b.v);
  const int d3 = orient2d_sign(a.v, b.v, p.v), d4 = orient2d_sign(a.v, b.v, q.v);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && on_segment_2d(p, q, a)) return true;
  if (d2 == 0 && on_segment_2d(p, q, b)) return true;
  if (d3 == 0 && on_segment_2d(a, b, p)) return true;
  if (d4 == 0 && on_segment_2d(a, b, q)) return true;
  return false;
}

bool point_in_triangle_2d(const P2& p, const P2& a, const P2& b, const P2& c) {
  const int s1 = orient2d_sign(a.v, b.v, p.v), s2 = orient2d_sign(b.v, c.v, p.v), s3 = orient2d_sign(c.v, a.v, p.v);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

bool coplanar_segment_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int drop = dominant_axis(a, b, c);
  const P2 p2 = project(p, drop), q2 = project(q, drop);
  const P2 a2 = project(a, drop), b2 = project(b, drop), c2 = project(c, drop);
  if (point_in_triangle_2d(p2, a2, b2, c2) || point_in_triangle_2d(q2, a2, b2, c2)) return true;
  return segments_intersect_2d(p2, q2, a2, b2) || segments_intersect_2d(p2, q2, b2, c2) ||
         segments_intersect_2d(p2, q2, c2, a2);
}

}  // namespace

bool segment_intersects_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int o1 = orient3d_sign(a, b, c, p), o2 = orient3d_sign(a, b, c, q);
  if (o1 * o2 > 0) return false;
  if (o1 == 0 && o2 == 0) return coplanar_segment_triangle(p, q, a, b, c);
  // The segment meets the plane in one point; the line pq passes through the closed triangle iff the
  // orientations of pq against its three edges agree (Pluecker test).
  const int s1 = orient3d_sign(p, q, a, b), s2 = orient3d_sign(p, q, b, c), s3 = orient3d_sign(p, q, c, a);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

bool triangles_intersect(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& q0, const Vec3& q1,
                         const Vec3& q2) {
  // Early exits: all of one triangle strictly on one side of the other's plane.
  const int a0 = orient3d_sign(p0, p1, p2, q0), a1 = orient3d_sign(p0, p1, p2, q1), a2 = orient3d_sign(p0, p1, p2, q2);
  if ((a0 > 0 && a1 > 0 && a2 > 0) || (a0 < 0 && a1 < 0 && a2 < 0)) return false;
  const int b0 = orient3d_sign(q0, q1, q2, p0), b1 = orient3d_sign(q0, q1, q2, p1), b2 = orient3d_sign(q0, q1, q2, p2);
  if ((b0 > 0 && b1 > 0 && b2 > 0) || (b0 < 0 && b1 < 0 && b2 < 0)) return false;
  return segment_intersects_triangle(p0, p1, q0, q1, q2) || segment_intersects_triangle(p1, p2, q0, q1, q2) ||
         segment_intersects_triangle(p2, p0, q0, q1, q2) || segment_intersects_triangle(q0, q1, p0, p1, p2) ||
         segment_intersects_triangle(q1, q2, p0, p1, p2) || segment_intersects_triangle(q2, q0, p0, p1, p2);
}

bool triangle_degenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
  if (a == b || b == c || c == a) return true;
  // Collinear iff every coordinate projection is collinear.
  for (int drop = 0; drop < 3; ++drop) {
    const P2 a2 = project(a, drop), b2 = project(b, drop), c2 = project(c, drop);
    if (orient2d_sign(a2.v, b2.v, c2.v) != 0) return false;
  }
  return true;
}

bool mesh_faces_intersect(const std::vector<Vec3>& V, const Triangle& f, const Triangle& g) {
  int shared = 0;
  int fi[3] = {-1, -1, -1};  // for each corner of f, the corner of g with the same index
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (f[i] == g[j]) {
        fi[i] = j;
        ++shared;
      }
  if (shared == 3) return true;
  if (shared == 0) return triangles_intersect(V[f[0]], V[f[1]], V[f[2]], V[g[0]], V[g[1]], V[g[2]]);
  if (shared == 1) {
    int i = 0, j = 0;
    while (fi[i] < 0) ++i;
    j = fi[i];
    // f = (v, a, b), g = (v, c, d): they meet beyond v iff ab meets g or cd meets f.
    const Vec3& a = V[f[(i + 1) % 3]];
    const Vec3& b = V[f[(i + 2) % 3]];
    const Vec3& c = V[g[(j + 1) % 3]];
    const Vec3& d = V[g[(j + 2) % 3]];
    return segment_intersects_triangle(a, b, V[g[0]], V[g[1]], V[g[2]]) ||
           segment_intersects_triangle(c, d, V[f[0]], V[f[1]], V[f[2]]);
  }
  // Two shared vertices: f = (v, w, a), g contains v, w and b.
  int k = 0;
  while (fi[k] >= 0) ++k;
  const Vec3& a = V[f[k]];
  const Vec3& v = V[f[(k + 1) % 3]];
  const Vec3& w = V[f[(k + 2) % 3]];
  Index bi = g[0];
  for (int j = 0; j < 3; ++j)
    if (g[j] != f[0] && g[j] != f[1] && g[j] != f[2]) bi = g[j];
  const Vec3& b = V[bi];
  if (orient3d_sign(v, w, a, b) != 0) return false;
  const int drop = dominant_axis(v, w, a);
  const P2 v2 = project(v, drop), w2 = project(w, drop), a2 = project(a, drop), b2 = project(b, drop);
  return orient2d_sign(v2.v, w2.v, a2.v) * orient2d_sign(v2.v, w2.v, b2.v) > 0;
}

double point_triangle_distance_squared(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Closest point by Voronoi regions of the triangle (C. Ericson, Real-Time Collision Detection, 5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).squaredNorm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).squaredNorm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();
}

namespace {

struct Box {
  Vec3 lo, hi;
};

bool boxes_overlap(const Box& a, const Box& b) {
  return a.lo.x() <= b.hi.x() && b.lo.x() <= a.hi.x() && a.lo.y() <= b.hi.y() && b.lo.y() <= a.hi.y() &&
         a.lo.z() <= b.hi.z() && b.lo.z() <= a.hi.z();
}

// Conservative test whether the plane of the triangle (thickened by pad) meets the box.
bool plane_meets_box(const Vec3& a, const Vec3& n, const Vec3& lo, const Vec3& hi, double pad) {
  const Vec3 center = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const double r = half.x() * std::fabs(n.x()) + half.y() * std::fabs(n.y()) + half.z() * std::fabs(n.z());
  return std::fabs(n.dot(center - a)) <= r + pad * n.norm();
}

}  // namespace

std::vector<FacePair> find_intersecting_faces(const std::vector<Vec3>& V, const std::vector<Triangle>& F,
                                              const FacePairSearchOptions& options) {
  std::vector<FacePair> result;
  const std::size_t m = F.size();
  if (m < 2) return result;
  const double tol = options.tolerance;
  const double tol2 = tol * tol;
  std::vector<Box> boxes(m);
  std::vector<char> skip(m, 0);
  Box all{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
  double extent_sum = 0;
  for (std::size_t f = 0; f < m; ++f) {
    const Vec3 &a = V[F[f][0]], &b = V[F[f][1]], &c = V[F[f][2]];
    Box box{a.cwiseMin(b).cwiseMin(c) - Vec3::Constant(tol), a.cwiseMax(b).cwiseMax(c) + Vec3::Constant(tol)};
    boxes[f] = box;
    all.lo = all.lo.cwiseMin(box.lo);
    all.hi = all.hi.cwiseMax(box.hi);
    extent_sum += (box.hi - box.lo).maxCoeff();
    skip[f] = triangle_degenerate(a, b, c);
  }
  // Cell size: about the mean face extent, but no more than ~64 cells per face on average overall.
  const Vec3 size = all.hi - all.lo;
  double h = std::max(extent_sum / static_cast<double>(m), 1e-300);
  const double max_cells = 64.0 * static_cast<double>(m);
  while ((size.x() / h + 1) * (size.y() / h + 1) * (size.z() / h + 1) > max_cells * 8.0) h *= 2.0;
  const auto cell_of = [&](double x, int axis) {
    return static_cast<std::int64_t>(std::floor((x - all.lo[axis]) / h));
  };
  const std::int64_t nx = cell_of(all.hi.x(), 0) + 1, ny = cell_of(all.hi.y(), 1) + 1;
  const auto key_of = [&](std::int64_t i, std::int64_t j, std::int64_t k) { return (k * ny + j) * nx + i; };

  std::vector<std::pair<std::int64_t, Index>> entries;
  entries.reserve(m * 4);
  for (std::size_t f = 0; f < m; ++f) {
    if (skip[f]) continue;
    const Box& box = boxes[f];
    const std::int64_t i0 = cell_of(box.lo.x(), 0), i1 = cell_of(box.hi.x(), 0);
    const std::int64_t j0 = cell_of(box.lo.y(), 1), j1 = cell_of(box.hi.y(), 1);
    const std::int64_t k0 = cell_of(box.lo.z(), 2), k1 = cell_of(box.hi.z(), 2);
    const bool big = (i1 - i0 + 1) * (j1 - j0 + 1) * (k1 - k0 + 1) > 27;
    const Vec3& a = V[F[f][0]];
    const Vec3 n = (V[F[f][1]] - a).cross(V[F[f][2]] - a);
    for (std::int64_t k = k0; k <= k1; ++k)
      for (std::int64_t j = j0; j <= j1; ++j)
        for (std::int64_t i = i0; i <= i1; ++i) {
          if (big) {
            const Vec3 lo = all.lo + Vec3(double(i), double(j), double(k)) * h;
            if (!plane_meets_box(a, n, lo, lo + Vec3::Constant(h), tol)) continue;
          }
          entries.emplace_back(key_of(i, j, k), static_cast<Index>(f));
        }
  }
  std::sort(entries.begin(), entries.end());

  for (std::size_t s = 0; s < entries.size();) {
    std::size_t e = s;
    while (e < entries.size() && entries[e].first == entries[s].first) ++e;
    const std::int64_t key = entries[s].first;
    for (std::size_t x = s; x < e; ++x)
      for (std::size_t y = x + 1; y < e; ++y) {
        Index f = entries[x].second, g = entries[y].second;
        if (f > g) std::swap(f, g);
        const Box &bf = boxes[f], &bg = boxes[g];
        if (!boxes_overlap(bf, bg)) continue;
        // Test each pair once: in the cell holding the low corner of the boxes' intersection.
        const Vec3 lo = bf.lo.cwiseMax(bg.lo);
        if (key_of(cell_of(lo.x(), 0), cell_of(lo.y(), 1), cell_of(lo.z(), 2)) != key) continue;
        bool hit = mesh_faces_intersect(V, F[f], F[g]);
        bool near = false;
        if (!hit && tol > 0) {
          for (int side = 0; side < 2 && !near; ++side) {
            const Triangle& t = side ? F[g] : F[f];
            const Triangle& o = side ? F[f] : F[g];
            const Vec3 n = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]);
            const double nn = n.squaredNorm();
            for (int c = 0; c < 3 && !near; ++c) {
              const Index v = o[c];
              if (v == t[0] || v == t[1] || v == t[2]) continue;
              const double h = n.dot(V[v] - V[t[0]]);
              if (h * h >= tol2 * nn) continue;  // farther than tol from the plane
              near = point_triangle_distance_squared(V[v], V[t[0]], V[t[1]], V[t[2]]) < tol2;
            }
          }
        }
        if (hit || near) {
          result.push_back(FacePair{f, g, hit});
          if (options.max_pairs && result.size() >= options.max_pairs) {
            std::sort(result.begin(), result.end(), [](const FacePair& p, const FacePair& q) {
              return p.f != q.f ? p.f < q.f : p.g < q.g;
            });
            return result;
          }
        }
      }
    s = e;
  }
  std::sort(result.begin(), result.end(),
            [](const FacePair& p, const FacePair& q) { return p.f != q.f ? p.f < q.f : p.g < q.g; });
  return result;
}

}  // namespace gamer
