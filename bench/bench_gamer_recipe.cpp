// GAMer 2's protein tutorial recipe (tests/cpp/gamer_recipe.h) on our SES of 2JHO at the 0.5 A and
// 1 A grids, printed as the Markdown table of docs/benchmarks.md: vertices, smallest and largest
// angle, faces with an angle below 15 degrees, volume change, intersecting face pairs, time. The
// issue's targets (GAMer 2 on its own molsurf surface: 10,963 vertices, 17.9 / 134.8 degrees, 0
// faces below 15, -0.33 %): >= 18, <= 135, 0, <= 11,000 vertices, |volume change| <= 0.3 %, 0 pairs.
//
// Usage: bench_gamer_recipe [data dir]   (default: $GAMER_DATA_DIR, the shared/data directory)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "gamer/analysis/intersections.h"
#include "gamer/conditioning/smooth.h"
#include "gamer/mesh/geometry.h"
#include "gamer/molecules/molecular_surface.h"
#include "gamer/molecules/molecule.h"

#include "gamer_recipe.h"  // tests/cpp: the recipe test_gamer_recipe.cpp holds 2JHO to

using namespace gamer;

int main(int argc, char** argv) {
  const char* env = std::getenv("GAMER_DATA_DIR");
  if (argc < 2 && !env) {
    std::fprintf(stderr, "usage: bench_gamer_recipe <shared/data directory> (or set GAMER_DATA_DIR)\n");
    return 2;
  }
  const std::string dir = argc > 1 ? argv[1] : env;
  Molecule mol = read_pdb(dir + "/proteins/2jho.pdb");
  assign_radii(mol);
  std::printf("| 2JHO SES grid | vertices | min angle (deg) | max angle (deg) | faces < 15 deg | volume change | "
              "intersecting pairs | surface [s] | recipe [s] |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const double spacing : {0.5, 1.0}) {
    MolecularSurfaceOptions o;
    o.spacing = spacing;
    const auto t0 = std::chrono::steady_clock::now();
    SurfaceMesh m = surface_from_arrays(molecular_surface(mol, o));
    const auto t1 = std::chrono::steady_clock::now();
    const std::size_t v0 = m.size<0>();
    const AngleRange a0 = angle_range_degrees(m);
    const double vol0 = signed_volume(m);
    gamer::testing::run_gamer_recipe(m);
    const auto t2 = std::chrono::steady_clock::now();
    const AngleRange a1 = angle_range_degrees(m);
    std::printf("| %.1f A | %zu → %zu | %.2f → %.2f | %.1f → %.1f | %zu | %+.2f %% | %zu | %.2f | %.2f |\n", spacing, v0,
                m.size<0>(), a0.min, a1.min, a0.max, a1.max, small_angle_faces(m).below,
                100 * (signed_volume(m) / vol0 - 1), self_intersections(m).size(),
                std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
    std::fflush(stdout);
  }
  return 0;
}
