// Benchmark of the analysis targets (issue 4): MDSB curvature <= 0.03 s and jet curvature <= 0.1 s
// on a 100k-face mesh (original GAMer: 0.26 s and 0.58 s), and the full report (quality, topology
// summary, self-intersections, MDSB curvature) on a 1M-face mesh <= 5 s.
// Usage: bench_analysis [mesh file for the 100k part (default: generated torus, 100,000 faces)]
//        [mesh file for the 1M part (default: generated torus, 1,000,000 faces)]
// Each figure is the best wall time of several runs, with the process CPU time (all threads) of
// that run; OMP_NUM_THREADS applies.
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

#include "gamer/analysis/curvature.h"
#include "gamer/analysis/distance.h"
#include "gamer/analysis/intersections.h"
#include "gamer/analysis/quality.h"
#include "gamer/io/io.h"
#include "gamer/mesh/primitives.h"

using namespace gamer;

namespace {
// Process CPU time (all threads), from getrusage: on a machine shared with other jobs the wall time
// includes waiting for a core, the CPU time does not.
double cpu_now() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec);
}
double g_best_cpu = 0;  // CPU seconds of the run with the best wall time
double best_of(int runs, const std::function<void()>& f) {
  double best = 1e30;
  for (int i = 0; i < runs; ++i) {
    const double c0 = cpu_now();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (wall < best) {
      best = wall;
      g_best_cpu = cpu_now() - c0;
    }
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  const SurfaceArrays small = argc > 1 ? read_surface(argv[1]) : torus(1.0, 0.4, 250, 200);
  const SurfaceArrays big = argc > 2 ? read_surface(argv[2]) : torus(1.0, 0.4, 1000, 500);
  std::printf("threads %d\n", omp_get_max_threads());
  std::printf("small mesh: %zu faces, %zu vertices\n", small.faces.size(), small.vertices.size());
  CurvatureOptions mdsb, jet;
  jet.method = CurvatureMethod::jet;
  std::size_t guard = 0;
  const double t_mdsb = best_of(5, [&] { guard += curvature(small, mdsb).mean.size(); });
  std::printf("mdsb_seconds %.4f cpu %.4f (target <= 0.03; original GAMer 0.26)\n", t_mdsb, g_best_cpu);
  const double t_jet = best_of(5, [&] { guard += curvature(small, jet).mean.size(); });
  std::printf("jet_seconds %.4f cpu %.4f (target <= 0.1; original GAMer 0.58)\n", t_jet, g_best_cpu);

  std::printf("big mesh: %zu faces, %zu vertices\n", big.faces.size(), big.vertices.size());
  double parts[5] = {0, 0, 0, 0, 0};
  const double t_report = best_of(3, [&] {
    auto t0 = std::chrono::steady_clock::now();
    auto lap = [&](int k) {
      const auto t1 = std::chrono::steady_clock::now();
      parts[k] = std::chrono::duration<double>(t1 - t0).count();
      t0 = t1;
    };
    const SurfaceMesh mesh = surface_from_arrays(big);
    lap(0);
    guard += mesh_quality(big).faces;
    lap(1);
    guard += topology_summary(mesh).components.size();
    lap(2);
    guard += self_intersections(big).size();
    lap(3);
    guard += curvature(big, mdsb).mean.size();
    lap(4);
  });
  std::printf("report_seconds %.3f cpu %.3f (target <= 5 for 1M faces): build %.3f quality %.3f topology %.3f "
              "intersections %.3f curvature %.3f (wall, last run)\n",
              t_report, g_best_cpu, parts[0], parts[1], parts[2], parts[3], parts[4]);
  const double t_dist = best_of(1, [&] { guard += static_cast<std::size_t>(surface_distance(small, small).hausdorff); });
  std::printf("hausdorff_small_seconds %.3f (both directions, vertices + 4 points per face)\n", t_dist);
  return guard == 0 ? 1 : 0;
}
