// Benchmark of the foundation targets (issue 2 §9): build a SurfaceMesh from the arrays of a closed
// ~1M-face mesh (target <= 1.0 s) and its resident memory per face (target <= 300 bytes).
// Usage: bench_mesh [subdivision level, default 8 -> 1,310,720 faces]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "gamer/mesh/primitives.h"
#include "gamer/mesh/surface_mesh.h"

namespace {
long resident_kib() {  // current RSS from /proc/self/statm
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * 4;
}
}  // namespace

int main(int argc, char** argv) {
  const int level = argc > 1 ? std::atoi(argv[1]) : 8;
  gamer::SurfaceArrays arrays = gamer::icosphere(level);
  const double faces = double(arrays.faces.size());
  double best = 1e30;
  long rss_delta_kib = 0;
  for (int run = 0; run < 3; ++run) {
    const long before = resident_kib();
    auto t0 = std::chrono::steady_clock::now();
    gamer::SurfaceMesh mesh = gamer::surface_from_arrays(arrays);
    auto t1 = std::chrono::steady_clock::now();
    rss_delta_kib = resident_kib() - before;
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    if (mesh.size<2>() != arrays.faces.size()) return 1;
  }
  std::printf("faces %.0f vertices %zu\n", faces, arrays.vertices.size());
  std::printf("build_from_arrays_seconds %.3f (target <= 1.0 for 1M faces; best of 3)\n", best);
  std::printf("mesh_resident_bytes_per_face %.1f (target <= 300)\n", rss_delta_kib * 1024.0 / faces);
  return 0;
}
