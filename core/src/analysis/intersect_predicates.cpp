// Filtered exact orient2d / orient3d (see intersections.h for the method and its source).
#include <cmath>
#include <vector>

#include "gamer/analysis/intersections.h"

namespace gamer::predicates {

namespace {

constexpr double kEps = 1.1102230246251565e-16;  // 2^-53, half an ulp of 1
// Shewchuk's a-priori bounds for the sign of the plainly evaluated determinant.
constexpr double kO2ErrA = (3.0 + 16.0 * kEps) * kEps;
constexpr double kO3ErrA = (7.0 + 56.0 * kEps) * kEps;

// An expansion: a sum of non-overlapping doubles, increasing magnitude, no zeros.
using Expansion = std::vector<double>;

inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

Expansion grow(const Expansion& e, double b) {
  Expansion h;
  h.reserve(e.size() + 1);
  double q = b;
  for (double ei : e) {
    double s, t;
    two_sum(q, ei, s, t);
    if (t != 0) h.push_back(t);
    q = s;
  }
  if (q != 0 || h.empty()) h.push_back(q);
  return h;
}
Expansion sum(Expansion e, const Expansion& f) {
  for (double fj : f) e = grow(e, fj);
  return e;
}
Expansion negate(Expansion e) {
  for (double& x : e) x = -x;
  return e;
}
Expansion scale(const Expansion& e, double b) {
  Expansion h;
  if (e.empty() || b == 0) return {0.0};
  h.reserve(2 * e.size());
  double q, t;
  two_product(e[0], b, q, t);
  if (t != 0) h.push_back(t);
  for (std::size_t i = 1; i < e.size(); ++i) {
    double big, small, s, r;
    two_product(e[i], b, big, small);
    two_sum(q, small, s, r);
    if (r != 0) h.push_back(r);
    two_sum(big, s, q, r);
    if (r != 0) h.push_back(r);
  }
  if (q != 0 || h.empty()) h.push_back(q);
  return h;
}
Expansion product(const Expansion& e, const Expansion& f) {
  Expansion acc{0.0};
  for (double fj : f) acc = sum(acc, scale(e, fj));
  return acc;
}
Expansion difference(double a, double b) {
  double x, y;
  two_sum(a, -b, x, y);
  if (y == 0) return {x};
  return {y, x};
}
int sign(const Expansion& e) {
  for (auto it = e.rbegin(); it != e.rend(); ++it)
    if (*it != 0) return *it > 0 ? 1 : -1;
  return 0;
}

// Sign of t[0] + ... + t[k-1], exactly, without the heap (k <= 24): Shewchuk's grow-expansion with zero
// elimination on the stack; the largest non-zero component of the expansion has the sign of the sum.
int sign_of_sum(const double* t, int k) {
  double h[32];
  int n = 0;
  for (int i = 0; i < k; ++i) {
    double q = t[i];
    int m = 0;
    for (int j = 0; j < n; ++j) {
      double s, e;
      two_sum(q, h[j], s, e);
      if (e != 0) h[m++] = e;
      q = s;
    }
    h[m++] = q;
    n = m;
  }
  for (int j = n - 1; j >= 0; --j)
    if (h[j] != 0) return h[j] > 0 ? 1 : -1;
  return 0;
}

// b - a when the subtraction is exact (its rounding error is zero), else false.
inline bool exact_difference(double b, double a, double& d) {
  double e;
  two_sum(b, -a, d, e);
  return e == 0;
}

int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy) {
  const Expansion ux = difference(bx, ax), uy = difference(by, ay);
  const Expansion vx = difference(cx, ax), vy = difference(cy, ay);
  return sign(sum(product(ux, vy), negate(product(uy, vx))));
}

int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Expansion u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = difference(b[k], a[k]);
    v[k] = difference(c[k], a[k]);
    w[k] = difference(d[k], a[k]);
  }
  // u . (v x w)
  Expansion det{0.0};
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    const Expansion cross = sum(product(v[k1], w[k2]), negate(product(v[k2], w[k1])));
    det = sum(det, product(u[k], cross));
  }
  return sign(det);
}

}  // namespace

int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double l = (bx - ax) * (cy - ay), r = (by - ay) * (cx - ax);
  const double det = l - r;
  const double bound = kO2ErrA * (std::abs(l) + std::abs(r));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  if (l == 0 && r == 0) return 0;  // both products exactly zero only if a difference is exactly zero
  // Exact differences (coordinates on a common grid, as on collinear box vertices): the determinant is
  // ux vy - uy vx of doubles, four terms exactly, summed on the stack.
  double ux, uy, vx, vy;
  if (exact_difference(bx, ax, ux) && exact_difference(by, ay, uy) && exact_difference(cx, ax, vx) &&
      exact_difference(cy, ay, vy)) {
    double t[4];
    two_product(ux, vy, t[0], t[1]);
    two_product(-uy, vx, t[2], t[3]);
    return sign_of_sum(t, 4);
  }
  return orient2d_exact(ax, ay, bx, by, cx, cy);
}

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double ux = b.x() - a.x(), uy = b.y() - a.y(), uz = b.z() - a.z();
  const double vx = c.x() - a.x(), vy = c.y() - a.y(), vz = c.z() - a.z();
  const double wx = d.x() - a.x(), wy = d.y() - a.y(), wz = d.z() - a.z();
  const double p1 = vy * wz, p2 = vz * wy, p3 = vz * wx, p4 = vx * wz, p5 = vx * wy, p6 = vy * wx;
  const double det = ux * (p1 - p2) + uy * (p3 - p4) + uz * (p5 - p6);
  const double perm = std::abs(ux) * (std::abs(p1) + std::abs(p2)) + std::abs(uy) * (std::abs(p3) + std::abs(p4)) +
                      std::abs(uz) * (std::abs(p5) + std::abs(p6));
  const double bound = kO3ErrA * perm;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  // Four points with one coordinate exactly equal lie in an axis-aligned plane (the faces of an enclosing
  // box): the determinant is exactly zero (a difference of doubles is 0 only for equal doubles). The
  // expansions would only confirm it, at a thousand times the cost, for every pair of neighbouring box faces.
  if ((ux == 0 && vx == 0 && wx == 0) || (uy == 0 && vy == 0 && wy == 0) || (uz == 0 && vz == 0 && wz == 0))
    return 0;
  // Exact differences: the determinant is a sum of six triple products of doubles, each four terms
  // exactly (two two_products), 24 terms summed on the stack instead of the heap expansions below.
  double e[9];
  const double* p[4] = {a.data(), b.data(), c.data(), d.data()};
  bool exact = true;
  for (int r = 0; r < 3 && exact; ++r)
    for (int k = 0; k < 3 && exact; ++k) exact = exact_difference(p[r + 1][k], p[0][k], e[3 * r + k]);
  if (exact) {
    // det = sum over the permutations (i, j, k) of sign * u_i v_j w_k.
    static constexpr int kPerm[6][4] = {{0, 1, 2, 1}, {1, 2, 0, 1}, {2, 0, 1, 1},
                                        {0, 2, 1, -1}, {1, 0, 2, -1}, {2, 1, 0, -1}};
    double t[24];
    int n = 0;
    for (const auto& q : kPerm) {
      double hi, lo;
      two_product(e[3 + q[1]], e[6 + q[2]], hi, lo);
      const double u = q[3] * e[q[0]];
      two_product(u, hi, t[n], t[n + 1]);
      two_product(u, lo, t[n + 2], t[n + 3]);
      n += 4;
    }
    return sign_of_sum(t, 24);
  }
  return orient3d_exact(a, b, c, d);
}

}  // namespace gamer::predicates
