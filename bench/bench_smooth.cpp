// Benchmark of the issue-3 speed targets for smoothing: smooth_surface (6 iterations; with the
// intersection guard, the default, and without it) and normal_smooth on jittered geodesic spheres of
// about 100k, 1M and 5M faces; prints times (normal_smooth as a first call and as a later one), the
// peak memory (VmHWM) up to the end of the guarded run, with one mesh alive at a time, and the growth
// exponent of the smoothing time.
//
// Usage: bench_smooth [faces ...]   (default 100000 1000000 5000000)
//        OMP_NUM_THREADS controls the threads (the targets are for 2).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "gamer/conditioning/normal_smooth.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/mesh/geometry.h"

using namespace gamer;

namespace {

// Geodesic sphere of frequency k: every icosahedron face split into k^2 triangles, vertices projected
// onto the unit sphere; 20 k^2 faces, 10 k^2 + 2 vertices.
SurfaceArrays geodesic_sphere(int k) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double raw[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                             {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int ico[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                          {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                          {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  SurfaceArrays out;
  // Lattice point (i, j) of face with corners A, B, C: A + i/k (B - A) + j/k (C - A). Shared points
  // are found by the key of their integer barycentric coordinates on the icosahedron's vertices.
  std::unordered_map<std::uint64_t, Index> index_of;
  auto key = [&](int a, int b, int c, int wa, int wb, int wc) {
    // Canonical: the (vertex, weight) pairs with nonzero weight, sorted by vertex.
    std::vector<std::pair<int, int>> p;
    if (wa) p.emplace_back(a, wa);
    if (wb) p.emplace_back(b, wb);
    if (wc) p.emplace_back(c, wc);
    std::sort(p.begin(), p.end());
    std::uint64_t h = 0;
    for (auto& [v, w] : p) h = h * 1000003u + std::uint64_t(v + 1) * 4096u + std::uint64_t(w);
    return h;
  };
  for (const auto& f : ico) {
    const Vec3 A(raw[f[0]][0], raw[f[0]][1], raw[f[0]][2]), B(raw[f[1]][0], raw[f[1]][1], raw[f[1]][2]),
        C(raw[f[2]][0], raw[f[2]][1], raw[f[2]][2]);
    std::vector<Index> row_index((k + 1) * (k + 2) / 2);
    auto local = [&](int i, int j) { return i * (k + 1) - i * (i - 1) / 2 + j; };  // i + j <= k
    for (int i = 0; i <= k; ++i)
      for (int j = 0; i + j <= k; ++j) {
        const int wa = k - i - j;
        const std::uint64_t kk = key(f[0], f[1], f[2], wa, i, j);
        auto [it, inserted] = index_of.try_emplace(kk, Index(out.vertices.size()));
        if (inserted) out.vertices.push_back((A + (B - A) * double(i) / k + (C - A) * double(j) / k).normalized());
        row_index[local(i, j)] = it->second;
      }
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        out.faces.push_back({row_index[local(i, j)], row_index[local(i + 1, j)], row_index[local(i, j + 1)]});
        if (i + j + 1 < k)
          out.faces.push_back(
              {row_index[local(i + 1, j)], row_index[local(i + 1, j + 1)], row_index[local(i, j + 1)]});
      }
  }
  return out;
}

// Every vertex moved by a uniform random vector of length up to `amount` edge lengths.
void jitter(SurfaceArrays& a, double amount, unsigned seed) {
  const double h = 4.0 * std::sqrt(3.14159265358979 / (std::sqrt(3.0) * double(a.faces.size())));  // edge length
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Vec3& p : a.vertices) {
    Vec3 d;
    do d = Vec3(u(gen), u(gen), u(gen));
    while (d.squaredNorm() > 1);
    p += amount * h * d;
  }
}

long peak_rss_mb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atol(line.c_str() + 6) / 1024;
  return -1;
}

double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<long> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atol(argv[i]));
  if (sizes.empty()) sizes = {100000, 1000000, 5000000};
  std::printf("threads %d\n", omp_get_max_threads());
  std::printf("%10s %10s %12s %12s %12s %12s %12s %12s %8s %8s %8s %10s\n", "faces", "vertices", "smooth6 [s]",
              "cpu [s]", "unguarded", "cpu [s]", "nsm. first", "nsm. later", "min0", "min6", "flips", "VmHWM MB");
  std::vector<std::pair<double, double>> points;
  for (long target : sizes) {
    const int k = std::max(1, int(std::lround(std::sqrt(double(target) / 20.0))));
    SurfaceArrays a = geodesic_sphere(k);
    jitter(a, 0.2, 1);
    // One mesh at a time, each built from the arrays, so that the peak memory is that of a user's
    // smoothing call (the mesh, the input arrays kept for the next run, the call's own arrays).
    // normal_smooth runs first, in a process whose heap has not held such arrays yet (a first call:
    // its fresh memory costs page faults), and again at the end (a later call).
    const auto normal_smooth_seconds = [&a] {
      SurfaceMesh copy = surface_from_arrays(a);
      const auto start = std::chrono::steady_clock::now();
      normal_smooth(copy);
      return seconds_since(start);
    };
    const double tn_first = normal_smooth_seconds();
    SurfaceMesh unguarded = surface_from_arrays(a);
    SmoothOptions o;
    o.iterations = 6;
    o.guard_intersections = false;
    auto t0 = std::chrono::steady_clock::now();
    double c0 = cpu_seconds();
    smooth_surface(unguarded, o);
    const double tu = seconds_since(t0), cu = cpu_seconds() - c0;
    unguarded = SurfaceMesh();
    SurfaceMesh mesh = surface_from_arrays(a);
    o.guard_intersections = true;
    t0 = std::chrono::steady_clock::now();
    c0 = cpu_seconds();
    const SmoothStats st = smooth_surface(mesh, o);
    const double ts = seconds_since(t0), cs = cpu_seconds() - c0;
    const long peak_mb = peak_rss_mb();
    const std::size_t faces = mesh.size<2>(), vertices = mesh.size<0>();
    mesh = SurfaceMesh();
    const double tn_later = normal_smooth_seconds();
    std::printf("%10zu %10zu %12.3f %12.3f %12.3f %12.3f %12.4f %12.4f %8.2f %8.2f %8zu %10ld\n", faces, vertices, ts,
                cs, tu, cu, tn_first, tn_later, st.min_angle_before, st.min_angle_after, st.flips, peak_mb);
    std::fflush(stdout);
    points.emplace_back(std::log(double(faces)), std::log(ts));
  }
  if (points.size() >= 2) {
    // Least-squares slope of log(time) against log(faces).
    double mx = 0, my = 0;
    for (auto& [x, y] : points) mx += x, my += y;
    mx /= points.size();
    my /= points.size();
    double sxy = 0, sxx = 0;
    for (auto& [x, y] : points) sxy += (x - mx) * (y - my), sxx += (x - mx) * (x - mx);
    std::printf("growth exponent of smooth time: %.3f\n", sxy / sxx);
  }
  return 0;
}
