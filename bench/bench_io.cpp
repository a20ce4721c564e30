// Benchmark of the surface mesh readers and writers (issue 2, section 9: read a 1M-face binary PLY in
// <= 1.5 s). Generates a closed torus with exactly 1,000,000 triangles (1000 x 500 quads), writes it
// in every format to /tmp and prints the best of 3 read and write times.
// Usage: bench_io [faces_u=1000] [faces_v=500] [dir=/tmp]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "bench_timing.h"
#include "gamer/io/io.h"

namespace {

gamer::SurfaceArrays torus(int nu, int nv) {
  gamer::SurfaceArrays m;
  const double R = 1.0, r = 0.35;
  m.vertices.reserve(static_cast<std::size_t>(nu) * nv);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      m.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return static_cast<gamer::Index>(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      m.markers.push_back(1 + (i * 4) / nu);
      m.markers.push_back(1 + (i * 4) / nu);
    }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const int nu = argc > 1 ? std::atoi(argv[1]) : 1000;
  const int nv = argc > 2 ? std::atoi(argv[2]) : 500;
  const std::string dir = argc > 3 ? argv[3] : "/tmp";
  const gamer::SurfaceArrays mesh = torus(nu, nv);
  std::printf("closed torus: %zu vertices, %zu faces\n", mesh.vertices.size(), mesh.faces.size());
  struct Case {
    const char* name;
    const char* ext;
    bool binary;
  };
  const Case cases[] = {{"PLY binary", "ply", true}, {"PLY ascii", "ply", false}, {"OFF", "off", false},
                        {"OBJ", "obj", false},       {"STL binary", "stl", true}, {"STL ascii", "stl", false}};
  int status = 0;
  std::printf("%-11s %10s %10s %10s\n", "format", "MB", "write s", "read s");
  for (const Case& c : cases) {
    const std::string path = dir + "/gamer_bench_io_" + (c.binary ? "bin." : "txt.") + c.ext;
    double tw = gamer_bench::best_of(3, [&] { gamer::write_surface(path, mesh, gamer::WriteOptions{c.binary}); });
    gamer::SurfaceArrays back;
    double tr = gamer_bench::best_of(3, [&] { back = gamer::read_surface(path); });
    const double mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
    std::printf("%-11s %10.1f %10.3f %10.3f\n", c.name, mb, tw, tr);
    if (back.faces.size() != mesh.faces.size()) {
      std::printf("  ERROR: read %zu faces back\n", back.faces.size());
      status = 1;
    }
    std::filesystem::remove(path);
  }
  std::printf("target: PLY binary read of 1M faces <= 1.5 s\n");
  return status;
}
