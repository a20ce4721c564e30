// Anisotropic normal smoothing (see gamer/normal_smooth.h).
#include "gamer/normal_smooth.h"

#include <omp.h>

#include <cmath>
#include <optional>
#include <string>

#include "edge_flip_detail.h"
#include "gamer/error.h"
#include "gamer/geometry.h"
#include "gamer/smooth.h"
#include "smooth_detail.h"

namespace gamer {

using namespace smooth_detail;

namespace {
// Total area of the faces of v with v placed at x.
double local_area(const SurfaceMesh& m, Index v, const Vec3& x, const std::vector<Index>& faces) {
  double a = 0;
  for (Index f : faces) {
    Index p, q;
    others(m.vertices(FaceId(f)), v, p, q);
    a += (position(m, p) - x).cross(position(m, q) - x).norm();
  }
  return 0.5 * a;
}
}  // namespace

void check_options(const NormalSmoothOptions& options) {
  if (!(options.anisotropy >= 0) || !std::isfinite(options.anisotropy))
    throw MeshError("normal_smooth: anisotropy must be finite and >= 0, got " + std::to_string(options.anisotropy));
  if (options.iterations < 0)
    throw MeshError("normal_smooth: iterations must be >= 0, got " + std::to_string(options.iterations));
}

NormalSmoothStats normal_smooth(SurfaceMesh& mesh, const NormalSmoothOptions& options, const std::vector<bool>* mask,
                                const ProgressCallback& progress) {
  check_options(options);
  if (mask && mask->size() < mesh.capacity<0>())
    throw MeshError("normal_smooth: mask has " + std::to_string(mask->size()) + " entries for " +
                    std::to_string(mesh.capacity<0>()) + " vertex handles");
  NormalSmoothStats stats;
  const AngleRange before = angle_range_degrees(mesh);
  stats.min_angle_before = before.min;
  stats.max_angle_before = before.max;
  if (options.iterations == 0 || mesh.size<2>() == 0) {
    stats.min_angle_after = before.min;
    stats.max_angle_after = before.max;
    return stats;
  }
  std::optional<SurfaceMesh> backup;
  if (progress) backup = mesh;
  try {
    const std::size_t nv = mesh.capacity<0>();
    const std::int64_t nf = static_cast<std::int64_t>(mesh.capacity<2>());
    VertexFaces vf;
    vf.build(mesh);  // topology does not change here
    const std::vector<std::uint8_t> cls = flip_detail::classify_vertices(mesh, vf);
    std::vector<Index> movable;
    mesh.for_each<0>([&](VertexId v) {
      if (cls[v.index] == kInterior && (!mask || (*mask)[v.index])) movable.push_back(v.index);
    });
    stats.free_vertices = movable.size();
    const std::int64_t nm = static_cast<std::int64_t>(movable.size());
    std::vector<Vec3> normal(static_cast<std::size_t>(nf)), average(static_cast<std::size_t>(nf)), moved(movable.size());
    std::vector<double> area(static_cast<std::size_t>(nf));
    std::vector<char> ok(movable.size()), ever(nv, 0);
    const SurfaceMesh& cm = mesh;
    for (int it = 0; it < options.iterations; ++it) {
#pragma omp parallel for schedule(static) if (nf > kParallelMin)
      for (std::int64_t i = 0; i < nf; ++i) {
        const FaceId f(static_cast<Index>(i));
        if (!cm.alive(f)) continue;
        const Vec3 a = face_area_vector(cm, f);
        const double l = a.norm();
        area[i] = 0.5 * l;
        normal[i] = l > 0 ? Vec3(a / l) : Vec3::Zero();
      }
      // Averaged normal of every face over its edge neighbours.
#pragma omp parallel for schedule(static) if (nf > kParallelMin)
      for (std::int64_t i = 0; i < nf; ++i) {
        const FaceId f(static_cast<Index>(i));
        if (!cm.alive(f)) continue;
        const Triangle& n = cm.vertices(f);
        const Vec3& ni = normal[i];
        Vec3 sum = Vec3::Zero();
        for (int k = 0; k < 3; ++k) {
          const Index a = n[k], b = n[(k + 1) % 3];  // this face runs a -> b
          for (const Index* p = vf.begin(a); p != vf.end(a); ++p) {
            if (*p == f.index) continue;
            const Triangle& g = cm.vertices(FaceId(*p));
            Index x, y;
            others(g, a, x, y);  // g = (a, x, y)
            double sign;
            if (y == b) sign = 1;        // g runs b -> a: consistent
            else if (x == b) sign = -1;  // g runs a -> b: inconsistent, reverse its normal
            else continue;
            const Vec3 nj = sign * normal[*p];
            sum += std::exp(options.anisotropy * ni.dot(nj)) * nj;
          }
        }
        const double l = sum.norm();
        average[i] = l > 0 ? Vec3(sum / l) : ni;
      }
#pragma omp parallel if (nm > kParallelMin)
      {
      std::vector<Index> faces;
#pragma omp for schedule(dynamic, 1024)
      for (std::int64_t i = 0; i < nm; ++i) {
        const Index v = movable[i];
        const Vec3& x = position(cm, v);
        Vec3 acc = Vec3::Zero();
        double wsum = 0;
        for (const Index* p = vf.begin(v); p != vf.end(v); ++p) {
          if (!(area[*p] > 0)) continue;
          Index ia, ib;
          others(cm.vertices(FaceId(*p)), v, ia, ib);
          const Vec3 &A = position(cm, ia), &B = position(cm, ib);
          Vec3 axis = B - A;
          const double la = axis.norm();
          if (!(la > 0)) continue;
          axis /= la;
          const Vec3& u = normal[*p];
          const Vec3 w = average[*p] - average[*p].dot(axis) * axis;
          Vec3 rotated = x;
          if (w.norm() > 1e-12) {
            const double theta = std::atan2(u.cross(w).dot(axis), u.dot(w));
            const Vec3 r = x - A;
            const double c = std::cos(theta), s = std::sin(theta);
            rotated = A + c * r + s * axis.cross(r) + (1 - c) * axis.dot(r) * axis;  // Rodrigues
          }
          acc += area[*p] * rotated;
          wsum += area[*p];
        }
        ok[i] = wsum > 0;
        if (ok[i]) {
          moved[i] = acc / wsum;
          ok[i] = moved[i].allFinite();
        }
        if (ok[i] && options.guard) {
          // Quality guard as in smooth_surface: the smallest angle around v must not get smaller.
          faces.assign(vf.begin(v), vf.end(v));
          const double before = local_max_cos(cm, v, x, faces), area0 = local_area(cm, v, x, faces);
          ok[i] = false;
          for (int attempt = 0; attempt < 3 && !ok[i]; ++attempt) {
            if (local_max_cos(cm, v, moved[i], faces) <= before + 1e-12 &&
                local_area(cm, v, moved[i], faces) <= 1.01 * area0)
              ok[i] = true;
            else
              moved[i] = x + 0.5 * (moved[i] - x);
          }
        }
      }
      }
      for (std::int64_t i = 0; i < nm; ++i) {
        if (!ok[i]) continue;
        Vec3& x = mesh.data(VertexId(movable[i])).position;
        if (moved[i] == x) continue;
        stats.max_displacement = std::max(stats.max_displacement, (moved[i] - x).norm());
        x = moved[i];
        ever[movable[i]] = 1;
      }
      stats.iterations = it + 1;
      if (progress && !progress(double(it + 1) / options.iterations,
                                "normal_smooth: pass " + std::to_string(it + 1) + " of " +
                                    std::to_string(options.iterations)))
        throw Cancelled();
    }
    for (char c : ever) stats.vertices_moved += c != 0;
  } catch (...) {
    if (backup) mesh = std::move(*backup);
    throw;
  }
  const AngleRange after = angle_range_degrees(mesh);
  stats.min_angle_after = after.min;
  stats.max_angle_after = after.max;
  return stats;
}

}  // namespace gamer
