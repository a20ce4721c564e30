// Benchmark of the coarsening target (issue 3, speed): coarsen_dense rate 1.6, one pass, on a
// ~100k-face jittered icosphere, target <= 0.1 s (the original GAMer: 1.46 s on the same machine
// class). Also times coarsen_flat and fill_holes on the same sphere. The guarded pass is timed on all
// threads (the default) and on one (its end-of-pass check shares hole groups between threads; on a
// machine whose other core is busy one thread is faster).
// Usage: bench_coarsen [geodesic frequency, default 71 -> 100,820 faces]
#include <omp.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <utility>

#include "bench_timing.h"
#include "gamer/conditioning/coarsen.h"
#include "gamer/mesh/geometry.h"
#include "gamer/mesh/primitives.h"
#include "gamer/mesh/surface_mesh.h"
#include "gamer/repair/fill_holes.h"

namespace {

// Geodesic sphere: every icosahedron face split into nu^2 triangles, points projected on the unit
// sphere, shared points welded; 20 nu^2 faces. Then each vertex moved by a random vector of
// length 10 % of the mean edge length.
gamer::SurfaceArrays jittered_geodesic_sphere(int nu, unsigned seed) {
  const gamer::SurfaceArrays ico = gamer::icosphere(0);
  gamer::SurfaceArrays out;
  std::map<std::tuple<long, long, long>, gamer::Index> weld;
  auto vertex = [&](const gamer::Vec3& p) {
    const gamer::Vec3 q = p.normalized();
    const auto key = std::make_tuple(std::lround(q.x() * 1e9), std::lround(q.y() * 1e9), std::lround(q.z() * 1e9));
    auto [it, inserted] = weld.try_emplace(key, static_cast<gamer::Index>(out.vertices.size()));
    if (inserted) out.vertices.push_back(q);
    return it->second;
  };
  for (const auto& f : ico.faces) {
    const gamer::Vec3 a = ico.vertices[f[0]], b = ico.vertices[f[1]], c = ico.vertices[f[2]];
    auto at = [&](int i, int j) { return vertex(a + (b - a) * (double(i) / nu) + (c - a) * (double(j) / nu)); };
    for (int i = 0; i < nu; ++i)
      for (int j = 0; i + j < nu; ++j) {
        out.faces.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 1 < nu) out.faces.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  const double h = 1.1 * 1.05146 / nu;  // ~ edge length of the geodesic sphere
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  for (auto& p : out.vertices) p += 0.1 * h * gamer::Vec3(g(rng), g(rng), g(rng)).normalized();
  return out;
}

double thread_cpu_seconds() {  // robust against other processes on a shared machine
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  const int nu = argc > 1 ? std::atoi(argv[1]) : 71;
  const gamer::SurfaceArrays arrays = jittered_geodesic_sphere(nu, 1);
  std::printf("faces %zu vertices %zu\n", arrays.faces.size(), arrays.vertices.size());

  gamer::CoarsenStats stats;
  const double t_dense = gamer_bench::best_of(5, [&] {
    gamer::SurfaceMesh mesh = gamer::surface_from_arrays(arrays);
    auto t0 = std::chrono::steady_clock::now();
    stats = gamer::coarsen_dense(mesh);  // rate 1.6, weight 10, one pass
    (void)t0;
  });
  // The timing above includes building the mesh; time the call alone too, with the intersection
  // guard (the default) on all threads and on one, and without it.
  const int all_threads = omp_get_max_threads();
  for (const auto& [guard, threads] : {std::pair{true, all_threads}, std::pair{true, 1}, std::pair{false, all_threads}}) {
    double t_call = 1e30, t_cpu = 1e30;
    gamer::CoarsenDenseOptions o;
    o.guard_intersections = guard;
    omp_set_num_threads(threads);
    for (int r = 0; r < 7; ++r) {
      gamer::SurfaceMesh mesh = gamer::surface_from_arrays(arrays);
      const double c0 = thread_cpu_seconds();
      auto t0 = std::chrono::steady_clock::now();
      stats = gamer::coarsen_dense(mesh, o);
      t_call = std::min(t_call, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      t_cpu = std::min(t_cpu, thread_cpu_seconds() - c0);
    }
    std::printf("coarsen_dense_one_pass_seconds%s %.4f wall, %.4f cpu of the calling thread, %d thread(s) (target <= 0.1; "
                "original GAMer 1.46; best of 7)\n",
                guard ? "" : "_unguarded", t_call, t_cpu, threads);
  }
  omp_set_num_threads(all_threads);
  std::printf("  with mesh construction %.4f\n", t_dense);
  std::printf("  vertices %zu -> %zu, min angle %.2f -> %.2f deg\n", stats.vertices_before, stats.vertices_after,
              stats.min_angle_before_deg, stats.min_angle_after_deg);
  if (argc > 2 && std::string(argv[2]) == "dense") {  // profiling: many dense passes only
    for (int r = 0; r < 20; ++r) {
      gamer::SurfaceMesh mesh = gamer::surface_from_arrays(arrays);
      gamer::coarsen_dense(mesh);
    }
    return 0;
  }

  double t_flat = 1e30;
  for (int r = 0; r < 3; ++r) {
    gamer::SurfaceMesh mesh = gamer::surface_from_arrays(arrays);
    auto t0 = std::chrono::steady_clock::now();
    stats = gamer::coarsen_flat(mesh);
    t_flat = std::min(t_flat, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("coarsen_flat_one_pass_seconds %.4f (vertices %zu -> %zu)\n", t_flat, stats.vertices_before,
              stats.vertices_after);

  // fill_holes: punch 20 holes of ~60 boundary edges and fill them.
  double t_fill = 1e30;
  gamer::FillHolesStats fs;
  for (int r = 0; r < 3; ++r) {
    gamer::SurfaceMesh mesh = gamer::surface_from_arrays(arrays);
    const gamer::SurfaceArrays ico = gamer::icosphere(0);
    for (int k = 0; k < 12; ++k) {
      std::vector<gamer::VertexId> doomed;
      mesh.for_each<0>([&](gamer::VertexId v) {
        if ((gamer::position(mesh, v) - ico.vertices[k]).norm() < 0.05) doomed.push_back(v);
      });
      for (auto v : doomed) mesh.remove(v);
    }
    for (auto v : mesh.isolated_vertices()) mesh.remove(v);
    auto t0 = std::chrono::steady_clock::now();
    fs = gamer::fill_holes(mesh);
    t_fill = std::min(t_fill, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("fill_holes_seconds %.4f (%zu holes, %zu faces and %zu vertices added, min new angle %.1f deg)\n",
              t_fill, fs.holes_filled, fs.faces_added, fs.vertices_added, fs.min_angle_new_deg);
  return 0;
}
