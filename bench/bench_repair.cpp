// repair_self_intersections on the tangled cell meshes of shared/data (and on single-TT, which has
// pleats but no intersection), then the GAMer-style pipeline of issue 3 (smooth 10; coarsen_dense x3;
// smooth 10; normal_smooth), printed as the Markdown table of docs/conditioning.md ("Repairing
// self-intersections"). Each mesh is run with pleat cutting off (pleat_angle 0, intersections only)
// and with the default (120 degrees).
//
// Usage: bench_repair [data dir]   (default: $GAMER_DATA_DIR, the shared/data directory)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "gamer/analysis/intersections.h"
#include "gamer/io/io.h"
#include "gamer/mesh/geometry.h"
#include "gamer/repair/repair_intersections.h"

#include "cell_pipeline.h"  // tests/cpp: the recipe the pipeline tests hold the meshes to

using namespace gamer;

int main(int argc, char** argv) {
  const char* env = std::getenv("GAMER_DATA_DIR");
  if (argc < 2 && !env) {
    std::fprintf(stderr, "usage: bench_repair <shared/data directory> (or set GAMER_DATA_DIR)\n");
    return 2;
  }
  const std::string dir = argc > 1 ? argv[1] : env;
  std::printf("| mesh | pleat angle | pairs | pleat faces | faces removed / added | volume change | Euler char. | "
              "time [s] | pipeline: min angle (deg) | faces < 15 deg | pairs |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"d001_dendrite.obj", "bouton_1_scholl.obj", "cru_ttubule/single-TT.off"})
    for (double pleat_angle : {0.0, 120.0}) {
      SurfaceMesh m = surface_from_arrays(read_surface(dir + "/cell_meshes/" + name));
      RepairIntersectionsOptions o;
      o.pleat_angle = pleat_angle;
      const auto t0 = std::chrono::steady_clock::now();
      const RepairIntersectionsStats s = repair_self_intersections(m, o);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      gamer::testing::run_cell_pipeline(m);
      const std::string pleats = pleat_angle > 0 ? std::to_string(s.pleat_faces_before) + " → " +
                                                       std::to_string(s.pleat_faces_after)
                                                 : "not cut";
      std::printf("| %s | %.0f | %zu → %zu | %s | %zu / %zu | %+.3f %% | %lld → %lld | %.2f | %.2f | %zu | %zu |\n",
                  name, pleat_angle, s.pairs_before, s.pairs_after, pleats.c_str(), s.faces_removed, s.faces_added,
                  100 * (s.volume_after / s.volume_before - 1), s.euler_before, s.euler_after, seconds,
                  angle_range_degrees(m).min, small_angle_faces(m).below, self_intersections(m).size());
      std::fflush(stdout);
    }
  return 0;
}
