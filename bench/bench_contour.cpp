// Benchmark of volume contouring (issue target: a 512^3 volume contours in <= 10 s with memory linear in
// its size). Usage: bench_contour [n=512] [periods=4]. Field: a gyroid level set
// (sin x cos y + sin y cos z + sin z cos x, `periods` periods across; 4 gives a surface crossing about 3 %
// of the samples, like a dense segmented cell volume), as float32.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "gamer/volumes/contour.h"
#include "gamer/volumes/volume.h"

using namespace gamer;

// User + system CPU seconds of the process (on a shared, loaded machine wall time overstates the cost).
static double cpu_seconds() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

static double peak_rss_mb() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 512;
  ScalarGrid g;
  g.dims = {n, n, n};
  g.values.resize(g.size());
  const double periods = argc > 2 ? std::atof(argv[2]) : 4.0;
  const double w = 2 * M_PI * periods / n;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        g.values[g.index(i, j, k)] =
            float(std::sin(w * i) * std::cos(w * j) + std::sin(w * j) * std::cos(w * k) + std::sin(w * k) * std::cos(w * i));
  const double input_mb = g.size() * 4.0 / 1048576.0;
  const double rss0 = peak_rss_mb();
  std::printf("grid %d^3 = %zu samples, input %.0f MB, peak RSS before %.0f MB\n", n, g.size(), input_mb, rss0);
  {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    ContourStats st;
    SurfaceArrays s = contour_grid(g, ContourOptions{0.3, true}, &st);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double out_mb = (s.vertices.size() * 24.0 + s.faces.size() * 12.0) / 1048576.0;
    std::printf("contour_grid (target <= 10 s): wall %.2f s, cpu %.2f s  V %zu F %zu comps %d  output %.0f MB  peak RSS %.0f MB\n",
                t, cpu_seconds() - c0, s.vertices.size(), s.faces.size(), st.components, out_mb, peak_rss_mb());
  }
  {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    VolumeSurfaceOptions o;
    o.isovalue = 0.3;
    VolumeSurfaceStats st;
    SurfaceArrays s = volume_surface(g, o, &st);
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("volume_surface (cavity search + contour): wall %.2f s, cpu %.2f s  V %zu F %zu  cavities %zu  peak RSS %.0f MB\n",
                t, cpu_seconds() - c0, s.vertices.size(), s.faces.size(), st.cavity_volumes.size(), peak_rss_mb());
  }
  return 0;
}
