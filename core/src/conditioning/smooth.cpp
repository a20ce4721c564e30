// LST-damped angle-weighted smoothing with edge flips (see gamer/conditioning/smooth.h for the method and sources).
#include "gamer/conditioning/smooth.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "conditioning/edge_flip_detail.h"
#include "conditioning/move_guard.h"
#include "conditioning/pass_frame.h"
#include "conditioning/smooth_detail.h"
#include "gamer/error.h"
#include "gamer/mesh/geometry.h"
#include "mesh/parallel_schedule.h"

namespace gamer {

using namespace smooth_detail;

// One scratch and one stamp store per thread of smooth_vertices (the stamps are sized to the mesh).
struct SmoothWorkspace::Impl {
  std::vector<MoveScratch> scratch;
  std::vector<StampStore> stamps;
  void fit(std::size_t threads) {
    if (scratch.size() >= threads) return;
    scratch.resize(threads);
    stamps.resize(threads);
    for (std::size_t t = 0; t < threads; ++t) scratch[t].stamps = &stamps[t];
  }
};
SmoothWorkspace::SmoothWorkspace() : impl(std::make_unique<Impl>()) {}
SmoothWorkspace::~SmoothWorkspace() = default;
SmoothWorkspace::SmoothWorkspace(SmoothWorkspace&&) noexcept = default;
SmoothWorkspace& SmoothWorkspace::operator=(SmoothWorkspace&&) noexcept = default;

AngleRange angle_range_degrees(const SurfaceMesh& mesh) {
  // Through corner cosines (law of cosines): one acos at the end instead of three atan2 per face.
  const std::int64_t nf = static_cast<std::int64_t>(mesh.capacity<2>());
  double max_cos = -1, min_cos = 1;
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) reduction(max : max_cos) reduction(min : min_cos) if (nf > kParallelMin)
  for (std::int64_t i = 0; i < nf; ++i) {
    const FaceId f(static_cast<Index>(i));
    if (!mesh.alive(f)) continue;
    const auto p = corners(mesh, f);
    const double a2 = (p[1] - p[2]).squaredNorm(), b2 = (p[2] - p[0]).squaredNorm(), c2 = (p[0] - p[1]).squaredNorm();
    const double a = std::sqrt(a2), b = std::sqrt(b2), c = std::sqrt(c2);
    if (!(a > 0 && b > 0 && c > 0)) {  // degenerate: a zero angle (and a straight one)
      max_cos = 1;
      min_cos = -1;
      continue;
    }
    const double cs[3] = {(b2 + c2 - a2) / (2 * b * c), (a2 + c2 - b2) / (2 * a * c), (a2 + b2 - c2) / (2 * a * b)};
    for (double x : cs) {
      max_cos = std::max(max_cos, std::min(1.0, x));
      min_cos = std::min(min_cos, std::max(-1.0, x));
    }
  }
  if (mesh.size<2>() == 0) return {};
  return {std::acos(max_cos) * kDeg, std::acos(min_cos) * kDeg};
}

SmallAngleFaces small_angle_faces(const SurfaceMesh& mesh, double angle, double pleat_angle) {
  const double cos_pleat = std::cos(pleat_angle / kDeg), cos_small = std::cos(angle / kDeg);
  std::vector<char> at_pleat(mesh.capacity<0>(), 0);
  mesh.for_each<1>([&](EdgeId e) {
    if (mesh.up_count(e) != 2) return;
    const std::vector<FaceId> f = mesh.up(e);
    const Vec3 a = face_area_vector(mesh, f[0]), b = face_area_vector(mesh, f[1]);
    if (a.dot(b) < cos_pleat * a.norm() * b.norm())
      for (Index v : mesh.vertices(e)) at_pleat[v] = 1;
  });
  SmallAngleFaces out;
  mesh.for_each<2>([&](FaceId f) {
    const auto p = corners(mesh, f);
    if (!(max_corner_cos((p[1] - p[2]).squaredNorm(), (p[2] - p[0]).squaredNorm(), (p[0] - p[1]).squaredNorm()) > cos_small))
      return;
    ++out.below;
    const auto& n = mesh.vertices(f);
    if (at_pleat[n[0]] || at_pleat[n[1]] || at_pleat[n[2]]) ++out.at_pleat;
  });
  return out;
}

namespace {

void check_rings(int rings, const char* where) {
  if (rings < 1 || rings > 5)
    throw InvalidArgument(std::string(where) + ": rings must be in 1..5, got " + std::to_string(rings));
}

// The record (unit normal, face_angle_key) of every live face, in one pass over the corners.
void face_records(const SurfaceMesh& m, LargeVector<StepFace>& records) {
  const std::int64_t nf = static_cast<std::int64_t>(m.capacity<2>());
  records.resize(static_cast<std::size_t>(nf));
  const auto at = [&](Index v) -> const Vec3& { return position(m, v); };
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) if (nf > kParallelMin)
  for (std::int64_t i = 0; i < nf; ++i) {
    const FaceId f(static_cast<Index>(i));
    if (m.alive(f)) records[i] = {face_normal(m, f), face_angle_key(m, f, at)};
  }
}

}  // namespace

void check_options(const SmoothOptions& options) {
  if (options.iterations < 0)
    throw InvalidArgument("smooth_surface: iterations must be >= 0, got " + std::to_string(options.iterations));
  check_rings(options.rings, "smooth_surface");
  if (!(options.noise_weight >= 0 && options.noise_weight <= 2))
    throw InvalidArgument("smooth_surface: noise_weight must be in [0, 2], got " + std::to_string(options.noise_weight));
  EdgeFlipOptions flip = options.flip;
  flip.preserve_ridges = options.preserve_ridges;
  flip.ridge_angle = options.ridge_angle;
  flip_detail::check_options(flip, "smooth_surface");
}

SmoothStats smooth_surface(SurfaceMesh& mesh, const SmoothOptions& options, const std::vector<bool>* mask,
                           const ProgressCallback& progress) {
  check_options(options);
  EdgeFlipOptions flip = options.flip;
  flip.preserve_ridges = options.preserve_ridges;
  flip.ridge_angle = options.ridge_angle;
  pass_frame::check_mask(mesh, mask, "smooth_surface");

  SmoothStats stats;
  pass_frame::record_angles_before(mesh, stats);

  pass_frame::run_restoring(mesh, progress, stats, [&] {
    const std::size_t nv = mesh.capacity<0>();
    VertexFaces vf;
    vf.build(mesh);
    const std::vector<std::uint8_t> cls = flip_detail::classify_vertices(mesh, vf);
    // With preserve_ridges: the sharp edges at each vertex (counted up to 3) and the other ends of the
    // first two. A vertex with two is on a ridge line and slides along it; one with one (a ridge's
    // end) or three or more (a corner) stays.
    std::vector<std::uint8_t> sharp(nv, 0);
    std::vector<std::array<Index, 2>> ends(nv, {kInvalidIndex, kInvalidIndex});
    if (options.preserve_ridges) {
      const double cos_ridge = std::cos(options.ridge_angle / kDeg);
      mesh.for_each<1>([&](EdgeId e) {
        FaceId f[2];
        int c = 0;
        mesh.for_each_up(e, [&](FaceId x) {
          if (c < 2) f[c] = x;
          ++c;
        });
        if (c != 2) return;
        const Vec3 a = face_area_vector(mesh, f[0]), b = face_area_vector(mesh, f[1]);
        const double la = a.norm(), lb = b.norm();
        if (!(la > 0 && lb > 0 && a.dot(b) < cos_ridge * la * lb)) return;
        const auto& n = mesh.vertices(e);
        for (int k = 0; k < 2; ++k) {
          std::uint8_t& count = sharp[n[k]];
          if (count < 2) ends[n[k]][count] = n[1 - k];
          count = static_cast<std::uint8_t>(std::min(3, count + 1));
        }
      });
    }
    LargeVector<Index> movable;
    std::vector<std::array<Index, 2>> slide;  // per movable vertex: its ridge line's ends, or invalid
    mesh.for_each<0>([&](VertexId v) {
      const std::uint8_t count = sharp[v.index];
      const bool sliding = count == 2, ridge_fixed = count == 1 || count == 3;
      if (ridge_fixed) ++stats.ridge_vertices;
      const bool selected = !mask || (*mask)[v.index];
      if (cls[v.index] == kInterior && selected && !ridge_fixed) {
        movable.push_back(v.index);
        slide.push_back(sliding ? ends[v.index] : std::array<Index, 2>{kInvalidIndex, kInvalidIndex});
        stats.ridge_sliding += sliding;
      }
    });
    stats.free_vertices = movable.size();
    stats.fixed_vertices = mesh.size<0>() - movable.size();
    std::vector<Index> valence = flip_detail::valences(mesh);

    const int threads = omp_get_max_threads();
    std::vector<StampStore> stamps(static_cast<std::size_t>(threads));
    LargeVector<StepFace> records;
    LargeVector<Vec3> umbrellas, moved(movable.size());
    LargeVector<char> ok(movable.size()), ever_moved(nv, 0);
    const std::int64_t nm = static_cast<std::int64_t>(movable.size());
    LargeVector<Index> step_vertices;
    LargeVector<Vec3> step_old;
    std::optional<MoveGuard> guard;
    flip_detail::FlipHooks hooks;
    if (options.guard_intersections) {
      guard.emplace(mesh);
      hooks.allowed = [&](Index a, Index b, Index p, Index n, Index apex, const Vec3& target) {
        return guard->flip_allowed(mesh, a, b, p, n, apex, target);
      };
      hooks.flipped = [&](FaceId o1, FaceId o2, FaceId n1, FaceId n2, Index apex, const Vec3& from) {
        guard->flipped(mesh, o1, o2, n1, n2, apex, from);
      };
    }

    for (int it = 0; it < options.iterations; ++it) {
      if (it > 0 && stats.flips_per_iteration.back() > 0) vf.build(mesh);  // flips changed the faces
      face_records(mesh, records);
      // Needed with any noise_weight: a folded star moves to its umbrella (vertex_move), and with
      // noise_weight 0 an empty table there was read out of bounds (a segfault).
      umbrellas.resize(nv);
      const std::int64_t n_slots = static_cast<std::int64_t>(nv);
#pragma omp parallel for schedule(dynamic, kBusyCoreChunk) if (n_slots > kParallelMin)
      for (std::int64_t i = 0; i < n_slots; ++i) {
        const Index v = static_cast<Index>(i);
        umbrellas[i] = umbrella_vector(mesh, v, [&](auto&& f) {
          for (const Index* p = vf.begin(v); p != vf.end(v); ++p) f(*p);
        });
      }
      const CsrSource src{&vf, &records, &umbrellas};
      const SurfaceMesh& cm = mesh;
#pragma omp parallel if (nm > kParallelMin)
      {
        MoveScratch s;
        s.stamps = &stamps[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 1024)
        for (std::int64_t i = 0; i < nm; ++i) {
          const auto& e = slide[static_cast<std::size_t>(i)];
          RidgeLine line;
          if (e[0] != kInvalidIndex) line = {position(cm, e[0]), position(cm, e[1])};
          ok[i] = vertex_move(cm, src, movable[i], options.rings, options.noise_weight, options.keep_volume, s, moved[i],
                              e[0] != kInvalidIndex ? &line : nullptr);
        }
      }
      stats.moves_put_back += guarded_step(mesh, vf, movable, moved, ok, guard ? &*guard : nullptr, step_vertices,
                                           step_old, stats.max_displacement, ever_moved);
      std::size_t flips = 0;
      if (options.flip_edges) {
        const EdgeFlipStats fs =
            flip_detail::flip_pass(mesh, flip, mask, cls, valence, guard ? &hooks : nullptr, options.cap_flips);
        flips = fs.flipped;
        stats.flips_refused += fs.rejected_intersection;
        stats.cap_flips += fs.cap_flips;
      }
      stats.flips_per_iteration.push_back(flips);
      stats.flips += flips;
      stats.iterations = it + 1;
      pass_frame::report_pass(progress, it + 1, options.iterations, "smooth_surface: iteration");
    }
    for (char c : ever_moved) stats.vertices_moved += c != 0;
  });
  return stats;
}

std::size_t smooth_vertices(SurfaceMesh& mesh, const std::vector<VertexId>& vertices, const VertexSmoothOptions& options,
                            SmoothWorkspace* workspace) {
  if (options.iterations < 0)
    throw InvalidArgument("smooth_vertices: iterations must be >= 0, got " + std::to_string(options.iterations));
  check_rings(options.rings, "smooth_vertices");
  if (!(options.noise_weight >= 0 && options.noise_weight <= 2))
    throw InvalidArgument("smooth_vertices: noise_weight must be in [0, 2], got " + std::to_string(options.noise_weight));
  SmoothWorkspace local_ws;
  SmoothWorkspace::Impl& ws = workspace ? *workspace->impl : *local_ws.impl;
  ws.fit(static_cast<std::size_t>(omp_get_max_threads()));
  // Distinct live vertices in the given order; then the interior ones among them.
  StampStore& dedupe = ws.stamps[0];
  dedupe.next(mesh.capacity<0>(), mesh.capacity<2>());
  std::vector<Index> list;
  for (VertexId v : vertices)
    if (mesh.alive(v) && dedupe.insert_vertex(v.index)) list.push_back(v.index);
  const std::int64_t n = static_cast<std::int64_t>(list.size());
  const int threads = n > kParallelMin ? omp_get_max_threads() : 1;
  const SurfaceMesh& cm = mesh;
  // The first step's moves come with the classification, from the neighbour tables it builds.
  std::vector<char> interior(list.size()), ok(list.size()), changed(list.size(), 0);
  std::vector<Vec3> moved(list.size());
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    MemoMeshSource::Memo memo;
    const MemoMeshSource src{{}, &memo};
#pragma omp for schedule(dynamic, 256)
    for (std::int64_t i = 0; i < n; ++i) {
      MoveScratch& s = ws.scratch[static_cast<std::size_t>(omp_get_thread_num())];
      s.faces.clear();
      src.for_each_face(cm, list[i], [&](Index f) { s.faces.push_back(f); });
      neighbour_table(cm, list[i], s.faces, s.table, s.seen);
      interior[i] = classify(cm, list[i], s.seen, s.table, s.queue, s.reached) == kInterior;
      ok[i] = interior[i] && options.iterations > 0 &&
              vertex_move_from_table(cm, src, list[i], options.rings, options.noise_weight, options.keep_volume, s, moved[i]);
    }
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < list.size(); ++i)
    if (interior[i]) {
      list[kept] = list[i];
      ok[kept] = ok[i];
      moved[kept] = moved[i];
      ++kept;
    }
  list.resize(kept);
  const std::int64_t nm = static_cast<std::int64_t>(kept);
  // Jacobi steps: every move is computed from the same positions, so threads may share the list.
  for (int it = 0; it < options.iterations; ++it) {
    if (it > 0) {
#pragma omp parallel num_threads(threads) if (threads > 1)
      {
        MemoMeshSource::Memo memo;  // the positions changed: a fresh memo
        const MemoMeshSource src{{}, &memo};
#pragma omp for schedule(dynamic, 256)
        for (std::int64_t i = 0; i < nm; ++i)
          ok[i] = vertex_move(cm, src, list[i], options.rings, options.noise_weight, options.keep_volume,
                              ws.scratch[static_cast<std::size_t>(omp_get_thread_num())], moved[i]);
      }
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!ok[i]) continue;
      Vec3& x = mesh.data(VertexId(list[i])).position;
      if (moved[i] != x) {
        x = moved[i];
        changed[i] = 1;
      }
    }
  }
  return static_cast<std::size_t>(std::count(changed.begin(), changed.end(), 1));
}

}  // namespace gamer
