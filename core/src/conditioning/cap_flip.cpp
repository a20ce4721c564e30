// Cap flips (see cap_flip.h).
#include "conditioning/cap_flip.h"

#include <algorithm>
#include <cmath>

#include "conditioning/smooth_detail.h"

namespace gamer::flip_detail {

namespace {

using smooth_detail::kDeg;
using smooth_detail::max_corner_cos;

double min_angle_deg(const Vec3& x, const Vec3& y, const Vec3& z) {
  return std::acos(max_corner_cos((y - z).squaredNorm(), (z - x).squaredNorm(), (x - y).squaredNorm())) * kDeg;
}

// The cap flip that moves `apex` (the third corner of the cap (a, b, apex), in oriented order) onto
// (a, b); `across` is the third corner of the face (b, a, across).
bool cap_flip_of(const SurfaceMesh& m, Index a, Index b, Index apex, Index across, CapFlip& out) {
  const Vec3 &A = position(m, a), &B = position(m, b), &C = position(m, apex), &D = position(m, across);
  const Vec3 ab = B - A;
  const double ab2 = ab.squaredNorm();
  if (!(ab2 > 0)) return false;
  const Vec3 ca = A - C, cb = B - C;
  if (!(ca.dot(cb) < std::cos(kCapAngle / kDeg) * std::sqrt(ca.squaredNorm() * cb.squaredNorm()))) return false;
  const double t = (C - A).dot(ab) / ab2;
  if (!(t > kCapFootMargin && t < 1 - kCapFootMargin)) return false;
  const Vec3 M = A + t * ab;
  // Before: the faces at the apex (the cap among them) and the face across; after: the apex's other
  // faces with the apex at M, and the two halves of the face across.
  double before = min_angle_deg(B, A, D), after = std::min(min_angle_deg(A, D, M), min_angle_deg(D, B, M));
  const double scale2 = std::max({ab2, (D - A).squaredNorm(), (D - B).squaredNorm()});
  bool folds = false;
  for_each_face_at(m, apex, [&](FaceId, Index u, Index w) {
    const Vec3 &U = position(m, u), &W = position(m, w);
    before = std::min(before, min_angle_deg(C, U, W));
    if (u == a && w == b) return;  // the cap: gone
    const Vec3 old_area = (U - C).cross(W - C), new_area = (U - M).cross(W - M);
    if (!(new_area.dot(old_area) > 0) || !(new_area.norm() > 1e-12 * scale2)) folds = true;
    after = std::min(after, min_angle_deg(M, U, W));
  });
  if (folds || !(after > before + 1e-6)) return false;
  out.apex = apex;
  out.target = M;
  out.gain = after - before;
  return true;
}

}  // namespace

bool cap_flip(const SurfaceMesh& m, Index a, Index b, Index p, Index n, CapFlip& out) {
  CapFlip at_p, at_n;
  const bool from_p = cap_flip_of(m, a, b, p, n, at_p);
  const bool from_n = cap_flip_of(m, b, a, n, p, at_n);
  if (!from_p && !from_n) return false;
  out = from_p && (!from_n || at_p.gain >= at_n.gain) ? at_p : at_n;
  return true;
}

}  // namespace gamer::flip_detail
