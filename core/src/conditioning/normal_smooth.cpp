// Anisotropic normal smoothing (see gamer/conditioning/normal_smooth.h).
#include "gamer/conditioning/normal_smooth.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "conditioning/edge_flip_detail.h"
#include "conditioning/move_guard.h"
#include "conditioning/pass_frame.h"
#include "conditioning/smooth_detail.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/error.h"
#include "gamer/mesh/geometry.h"
#include "mesh/parallel_schedule.h"

namespace gamer {

using namespace smooth_detail;

namespace {

// Total area of the faces [begin, end) of v with v placed at x.
double local_area(const SurfaceMesh& m, Index v, const Vec3& x, const Index* begin, const Index* end) {
  double a = 0;
  for (const Index* f = begin; f != end; ++f) {
    Index p, q;
    others(m.vertices(FaceId(*f)), v, p, q);
    a += (position(m, p) - x).cross(position(m, q) - x).norm();
  }
  return 0.5 * a;
}

// Cosine of the smallest angle of a triangle from its squared sides: the smallest angle is opposite
// the shortest side (law of sines), so one square root suffices. 1 for a degenerate triangle.
inline double min_angle_cos(double a2, double b2, double c2) {
  double s, u, w;
  if (a2 <= b2 && a2 <= c2) s = a2, u = b2, w = c2;
  else if (b2 <= c2) s = b2, u = a2, w = c2;
  else s = c2, u = a2, w = b2;
  const double d = std::sqrt(u * w);
  return d > 0 ? std::min(1.0, (u + w - s) / (2 * d)) : 1.0;
}

// A move may turn no face of its vertex by more than this (cosine of 30 degrees): one pass turns
// faces by a few degrees, and larger turns fold the star onto itself (seen on a protein surface).
constexpr double kMaxTurnCos = 0.86602540378443865;

// Whether every face [begin, end) of v, with v placed at x, has a smallest angle whose cosine is at
// most `limit` and turns by at most 30 degrees from its normal in fd (stops at the first that fails).
template <class FaceRecords>
bool angles_within(const SurfaceMesh& m, Index v, const Vec3& x, const Index* begin, const Index* end, double limit,
                   const FaceRecords& fd) {
  for (const Index* f = begin; f != end; ++f) {
    Index a, b;
    others(m.vertices(FaceId(*f)), v, a, b);
    const Vec3 &pa = position(m, a), &pb = position(m, b);
    if (min_angle_cos((pa - pb).squaredNorm(), (x - pb).squaredNorm(), (x - pa).squaredNorm()) > limit) return false;
    const Vec3 n = (pa - x).cross(pb - x);  // the face (v, a, b) keeps its orientation
    const double along = n.dot(fd[*f].normal);  // |n| cos(turn), compared squared (no root)
    if (!(along > 0 && along * along >= kMaxTurnCos * kMaxTurnCos * n.squaredNorm())) return false;
  }
  return true;
}

// What normal smoothing keeps per face, in one 64-byte record (one cache line): the vertex pass
// reads all of it for every face of a vertex.
struct FaceData {
  Vec3 normal, average;  // unit normal; averaged unit normal
  double area, min_cos;  // area; cosine of the smallest angle
  FaceData() {}          // no zeroing: every field is written before it is read
};

}  // namespace

void check_options(const NormalSmoothOptions& options) {
  if (!(options.anisotropy >= 0) || !std::isfinite(options.anisotropy))
    throw InvalidArgument("normal_smooth: anisotropy must be finite and >= 0, got " + std::to_string(options.anisotropy));
  if (options.iterations < 0)
    throw InvalidArgument("normal_smooth: iterations must be >= 0, got " + std::to_string(options.iterations));
}

NormalSmoothStats normal_smooth(SurfaceMesh& mesh, const NormalSmoothOptions& options, const std::vector<bool>* mask,
                                const ProgressCallback& progress) {
  check_options(options);
  pass_frame::check_mask(mesh, mask, "normal_smooth");
  NormalSmoothStats stats;
  const AngleRange before = pass_frame::record_angles_before(mesh, stats);
  if (options.iterations == 0 || mesh.size<2>() == 0) {
    stats.min_angle_after = before.min;
    stats.max_angle_after = before.max;
    return stats;
  }
  pass_frame::run_restoring(mesh, progress, stats, [&] {
    const std::size_t nv = mesh.capacity<0>();
    const std::int64_t nf = static_cast<std::int64_t>(mesh.capacity<2>());
    VertexFaces vf;
    vf.build(mesh);  // topology does not change here
    const std::vector<std::uint8_t> cls = flip_detail::classify_vertices(mesh, vf);
    std::vector<Index> movable;
    // Reserved: grown by doubling, its freed buffers made glibc give the heap's top back, and every
    // later call faulted its arrays in again (about 1,000 page faults a call on the 100k sphere).
    movable.reserve(nv);
    mesh.for_each<0>([&](VertexId v) {
      if (cls[v.index] == kInterior && (!mask || (*mask)[v.index])) movable.push_back(v.index);
    });
    stats.free_vertices = movable.size();
    const std::int64_t nm = static_cast<std::int64_t>(movable.size());
    LargeVector<FaceData> fd(static_cast<std::size_t>(nf));  // 64 bytes a face: huge pages (large_vector.h)
    LargeVector<Vec3> moved(movable.size());
    std::vector<char> ok(movable.size()), ever(nv, 0);
    const SurfaceMesh& cm = mesh;
    std::optional<MoveGuard> guard;
    if (options.guard_intersections) guard.emplace(mesh);
    LargeVector<Index> step_vertices;
    LargeVector<Vec3> step_old;
    for (int it = 0; it < options.iterations; ++it) {
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) if (nf > kParallelMin)
      for (std::int64_t i = 0; i < nf; ++i) {
        const FaceId f(static_cast<Index>(i));
        if (!cm.alive(f)) continue;
        const auto p = corners(cm, f);
        const Vec3 a = area_vector(p[0], p[1], p[2]);
        const double l = a.norm();
        fd[i].area = 0.5 * l;
        fd[i].normal = l > 0 ? Vec3(a / l) : Vec3::Zero();
        fd[i].min_cos = min_angle_cos((p[1] - p[2]).squaredNorm(), (p[2] - p[0]).squaredNorm(), (p[0] - p[1]).squaredNorm());
      }
      // Averaged normal of every face over its edge neighbours (found in the faces of the edge's
      // first vertex; reversed across an inconsistent edge).
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) if (nf > kParallelMin)
      for (std::int64_t i = 0; i < nf; ++i) {
        const FaceId f(static_cast<Index>(i));
        if (!cm.alive(f)) continue;
        const Triangle& n = cm.vertices(f);
        FaceData& d = fd[i];
        Vec3 sum = Vec3::Zero();
        for (int k = 0; k < 3; ++k) {
          const Index a = n[k], b = n[(k + 1) % 3];  // this face runs a -> b
          for (const Index* p = vf.begin(a); p != vf.end(a); ++p) {
            if (*p == f.index) continue;
            const Triangle& g = cm.vertices(FaceId(*p));
            const int ia = g[0] == a ? 0 : (g[1] == a ? 1 : 2);
            double sign;
            if (g[(ia + 2) % 3] == b) sign = 1;        // g runs b -> a: consistent
            else if (g[(ia + 1) % 3] == b) sign = -1;  // g runs a -> b: inconsistent, reverse its normal
            else continue;
            const double dot = sign * d.normal.dot(fd[*p].normal);
            sum += (sign * std::exp(options.anisotropy * dot)) * fd[*p].normal;
          }
        }
        const double l = sum.norm();
        d.average = l > 0 ? Vec3(sum / l) : d.normal;
      }
#pragma omp parallel for schedule(dynamic, 1024) if (nm > kParallelMin)
      for (std::int64_t i = 0; i < nm; ++i) {
        const Index v = movable[i];
        const Vec3& x = position(cm, v);
        Vec3 acc = Vec3::Zero();
        double wsum = 0;
        for (const Index* p = vf.begin(v); p != vf.end(v); ++p) {
          const FaceData& d = fd[*p];
          if (!(d.area > 0)) continue;
          Index ia, ib;
          others(cm.vertices(FaceId(*p)), v, ia, ib);
          const Vec3 &A = position(cm, ia), &B = position(cm, ib);
          Vec3 axis = B - A;
          const double la = axis.norm();
          if (!(la > 0)) continue;
          axis /= la;
          // Rotate x about the edge A-B by the angle that turns the face normal u (perpendicular to
          // the axis) to w, the averaged normal projected onto the plane perpendicular to the axis:
          // cos = u . w / |w|, sin = (u x w) . axis / |w| (Rodrigues' formula, no trigonometry).
          const Vec3& u = d.normal;
          const Vec3 w = d.average - d.average.dot(axis) * axis;
          const double lw = w.norm();
          Vec3 rotated = x;
          if (lw > 1e-12) {
            const double c = u.dot(w) / lw, s = u.cross(w).dot(axis) / lw;
            const Vec3 r = x - A;
            rotated = A + c * r + s * axis.cross(r) + (1 - c) * axis.dot(r) * axis;
          }
          acc += d.area * rotated;
          wsum += d.area;
        }
        ok[i] = wsum > 0;
        if (ok[i]) {
          moved[i] = acc / wsum;
          ok[i] = moved[i].allFinite();
        }
        if (ok[i] && options.guard) {
          // Quality guard as in smooth_surface: the smallest angle around v must not get smaller,
          // nor its faces' area grow by more than 1 % (the values at x are the per-face ones).
          double before = -1, area0 = 0;
          for (const Index* p = vf.begin(v); p != vf.end(v); ++p) {
            before = std::max(before, fd[*p].min_cos);
            area0 += fd[*p].area;
          }
          ok[i] = false;
          for (int attempt = 0; attempt < 3 && !ok[i]; ++attempt) {
            if (angles_within(cm, v, moved[i], vf.begin(v), vf.end(v), before + 1e-12, fd) &&
                local_area(cm, v, moved[i], vf.begin(v), vf.end(v)) <= 1.01 * area0)
              ok[i] = true;
            else
              moved[i] = x + 0.5 * (moved[i] - x);
          }
        }
      }
      stats.moves_put_back += guarded_step(mesh, vf, movable, moved, ok, guard ? &*guard : nullptr, step_vertices,
                                           step_old, stats.max_displacement, ever, it + 1 == options.iterations);
      stats.iterations = it + 1;
      pass_frame::report_pass(progress, it + 1, options.iterations, "normal_smooth: pass");
    }
    for (char c : ever) stats.vertices_moved += c != 0;
  });
  return stats;
}

}  // namespace gamer
