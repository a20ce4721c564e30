// Before/after statistics of the GAMer-style conditioning pipeline of issue 3 (smooth 10;
// coarsen_dense x3; smooth 10; normal_smooth) on the real cell meshes, printed as the Markdown
// table of docs/conditioning.md.
//
// Usage: bench_pipeline [data dir]   (default: $GAMER_DATA_DIR, the shared/data directory)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "gamer/io/io.h"
#include "gamer/mesh/geometry.h"

#include "cell_pipeline.h"  // tests/cpp: the recipe the pipeline tests hold the meshes to

using namespace gamer;

int main(int argc, char** argv) {
  const char* env = std::getenv("GAMER_DATA_DIR");
  if (argc < 2 && !env) {
    std::fprintf(stderr, "usage: bench_pipeline <shared/data directory> (or set GAMER_DATA_DIR)\n");
    return 2;
  }
  const std::string dir = argc > 1 ? argv[1] : env;
  const char* meshes[] = {"d001_dendrite.obj",
                          "bouton_1_scholl.obj",
                          "spines/mushroom_spine.stl",
                          "spines/mushroom_spine_apparatus.stl",
                          "cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj",
                          "cru_ttubule/single-TT.off"};
  std::printf("| mesh | vertices | faces | min angle (deg) | max angle (deg) | faces < 15 deg (at pleats) | "
              "volume change | time [s] |\n|---|---|---|---|---|---|---|---|\n");
  for (const char* name : meshes) {
    SurfaceMesh m = surface_from_arrays(read_surface(dir + "/cell_meshes/" + name));
    const std::size_t v0 = m.size<0>(), f0 = m.size<2>();
    const AngleRange a0 = angle_range_degrees(m);
    const SmallAngleFaces s0 = small_angle_faces(m);
    const double vol0 = signed_volume(m);
    const auto t0 = std::chrono::steady_clock::now();
    gamer::testing::run_cell_pipeline(m);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const AngleRange a1 = angle_range_degrees(m);
    const SmallAngleFaces s1 = small_angle_faces(m);
    std::printf("| %s | %zu → %zu | %zu → %zu | %.2f → %.2f | %.1f → %.1f | %zu (%zu) → %zu (%zu) | %+.2f %% | %.2f |\n",
                name, v0, m.size<0>(), f0, m.size<2>(), a0.min, a1.min, a0.max, a1.max, s0.below, s0.at_pleat,
                s1.below, s1.at_pleat, 100 * (signed_volume(m) / vol0 - 1), seconds);
    std::fflush(stdout);
  }
  return 0;
}
