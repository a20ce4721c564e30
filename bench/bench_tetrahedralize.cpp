// Benchmark of gamer::tetrahedralize against TetGen alone on the same surface (issue 6 targets):
//   time:   ours end to end <= 1.15 x TetGen alone (tetgenio filled + tetrahedralize()), 100k faces
//   memory: ours peak <= 1.5 x TetGen's own peak, 500k faces
// Every run is a fresh forked process, so peak RSS (getrusage) is per run. The surface is a wavy torus made
// here (no data files), closed, genus 1, triangles of aspect about 1.
//
// Usage: bench_tetrahedralize [faces=100000] [switches-quality e.g. q1.3/10] [repeats=1]
// Prints one line per run and a summary with the ratios.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <tetgen.h>

#include "gamer/tetrahedralization/tetrahedralize.h"
#include "tetrahedralization/tet_plc.h"
#include "tetrahedralization/tetgen_io.h"

using namespace gamer;

namespace {

SurfaceArrays wavy_torus(std::size_t faces) {
  const double R = 1.0, r = 0.3;
  const std::size_t nv = std::max<std::size_t>(8, std::size_t(std::sqrt(double(faces) / 2.0 * r / R)));
  const std::size_t nu = std::max<std::size_t>(8, faces / (2 * nv));
  SurfaceArrays s;
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * double(i) / double(nu), v = 2 * M_PI * double(j) / double(nv);
      const double rr = r * (1.0 + 0.08 * std::sin(5 * u) * std::sin(3 * v));
      s.vertices.emplace_back((R + rr * std::cos(v)) * std::cos(u), (R + rr * std::cos(v)) * std::sin(u), rr * std::sin(v));
    }
  const auto id = [&](std::size_t i, std::size_t j) { return Index((i % nu) * nv + (j % nv)); };
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      s.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  s.markers.assign(s.faces.size(), 1);
  return s;
}

struct Run {
  double seconds = 0, tetgen_seconds = 0;
  double cpu = 0;           // user + system seconds of the run's process and its children
  double self_cpu = 0;      // of the run's process alone (ours: the caller side)
  long self_kb = 0;         // peak RSS of the run's process alone
  long peak_kb = 0;         // peak RSS of the run's process (+ the TetGen child's own growth for ours)
  long parent_kb = 0, child_kb = 0, shared_kb = 0;
  long cells = 0;
};

// Runs f in a forked child; it writes a Run back through a pipe. The child's peak RSS comes from wait4.
template <class F>
Run in_child(F f) {
  int fd[2];
  if (pipe(fd) != 0) std::abort();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Run r = f();
    if (write(fd[1], &r, sizeof r) != sizeof r) _exit(2);
    _exit(0);
  }
  close(fd[1]);
  Run r;
  const ssize_t got = read(fd[0], &r, sizeof r);
  close(fd[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  if (got != sizeof r || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "benchmark child failed (status %d)\n", status);
    std::exit(1);
  }
  r.parent_kb = ru.ru_maxrss;  // includes the peaks of its own waited-for children
  r.cpu = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return r;
}

double cpu_of(int who) {
  rusage ru{};
  getrusage(who, &ru);
  return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}
long self_peak_kb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

int main(int argc, char** argv) {
  const std::size_t faces = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 100000;
  const std::string quality = argc > 2 ? argv[2] : "q1.3/10";
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 1;
  TetOptions opt;
  if (quality == "none") {
    opt.quality = false;
  } else {
    std::sscanf(quality.c_str(), "q%lf/%lf", &opt.max_radius_edge_ratio, &opt.min_dihedral_angle);
  }
  const std::string switches = tetgen_switches(opt, true, false);
  {
    const SurfaceArrays s = wavy_torus(faces);
    std::printf("surface: wavy torus, %zu vertices, %zu faces; TetGen switches %s\n", s.vertices.size(),
                s.faces.size(), switches.c_str());
  }
  std::fflush(stdout);
  double best_tetgen = 1e300, best_ours = 1e300, best_tetgen_wall = 1e300, best_ours_wall = 1e300;
  long tetgen_peak = 0, ours_peak = 0;
  for (int rep = 0; rep < repeats; ++rep) {
    // TetGen alone: tetgenio filled as the core fills it (fill_tetgenio), one region point, tetrahedralize().
    const Run a = in_child([&] {
      SurfaceArrays s = wavy_torus(faces);
      const double t0 = now(), c0 = cpu_of(RUSAGE_SELF);
      tetgenio in, out;
      // Moved, not copied: the peak stays the arrays plus tetgenio, as for a program filling tetgenio itself.
      Plc plc;
      plc.vertices = std::move(s.vertices);
      plc.faces = std::move(s.faces);
      plc.markers = std::move(s.markers);
      plc.regions = {1.0, 0.0, 0.0, 1.0, -1.0};  // on the torus' core circle
      fill_tetgenio(plc, in);
      tetgenbehavior b;
      std::vector<char> sw(switches.begin(), switches.end());
      sw.push_back('\0');
      b.parse_commandline(sw.data());
      const double t1 = now();
      tetrahedralize(&b, &in, &out);
      Run r;
      r.tetgen_seconds = now() - t1;
      r.seconds = now() - t0;
      r.self_cpu = cpu_of(RUSAGE_SELF) - c0;
      r.self_kb = self_peak_kb();
      r.cells = out.numberoftetrahedra;
      return r;
    });
    // Ours, end to end: checks, region point search, fork, TetGen, transfer into TetArrays.
    const Run b = in_child([&] {
      std::vector<Domain> ds(1);
      ds[0].surface = wavy_torus(faces);
      ds[0].marker = 1;
      const double t0 = now(), c0 = cpu_of(RUSAGE_SELF);
      const TetResult res = tetrahedralize(ds, opt);
      Run r;
      r.seconds = now() - t0;
      r.self_cpu = cpu_of(RUSAGE_SELF) - c0;
      r.cpu = r.self_cpu + cpu_of(RUSAGE_CHILDREN);
      r.self_kb = self_peak_kb();
      r.tetgen_seconds = res.stats.tetgen_seconds;
      r.cells = long(res.mesh.cells.size());
      r.child_kb = res.stats.child_max_rss_kb;
      r.shared_kb = res.stats.rss_at_fork_kb;
      std::printf("  ours: check+region points %.3f s, TetGen %.3f s, total %.3f s\n", res.stats.check_seconds,
                  res.stats.tetgen_seconds, r.seconds);
      std::fflush(stdout);
      return r;
    });
    // Peak of ours: the caller's peak plus what the TetGen child added beyond the pages it shared with
    // the caller at the fork (upper bound: both peaks need not coincide).
    const long ours_kb = b.self_kb + std::max(0L, b.child_kb - b.shared_kb);
    std::printf("run %d: TetGen alone wall %.3f s, CPU %.3f s, peak %.1f MB, %ld tets\n", rep, a.seconds,
                a.self_cpu, a.self_kb / 1024.0, a.cells);
    std::printf("run %d: ours       wall %.3f s, CPU %.3f s (caller %.3f s + TetGen child %.3f s), peak %.1f MB "
                "(caller %.1f MB + child %.1f MB - shared at fork %.1f MB), %ld tets\n",
                rep, b.seconds, b.cpu, b.self_cpu, b.cpu - b.self_cpu, ours_kb / 1024.0, b.self_kb / 1024.0,
                b.child_kb / 1024.0, b.shared_kb / 1024.0, b.cells);
    std::fflush(stdout);
    best_tetgen = std::min(best_tetgen, a.self_cpu);
    best_ours = std::min(best_ours, b.cpu);
    best_tetgen_wall = std::min(best_tetgen_wall, a.seconds);
    best_ours_wall = std::min(best_ours_wall, b.seconds);
    tetgen_peak = std::max(tetgen_peak, a.self_kb);
    ours_peak = std::max(ours_peak, ours_kb);
  }
  // CPU time is the measure on a shared machine; wall time is printed too.
  std::printf("summary: faces %zu, CPU time ours/TetGen = %.3f (target <= 1.15), wall time ours/TetGen = %.3f, "
              "peak memory ours/TetGen = %.3f (target <= 1.5)\n",
              faces, best_ours / best_tetgen, best_ours_wall / best_tetgen_wall, double(ours_peak) / double(tetgen_peak));
  return 0;
}
