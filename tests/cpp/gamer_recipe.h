#pragma once
// GAMer 2's protein tutorial recipe (ctlee/gamer_tutorials, meshingprotein): smooth 5 with
// preserve_ridges; then 5 rounds of coarse_dense(rate 2, 3 passes), coarse_flat(rate 0.1, 3 passes),
// smooth 3; then smooth 10, every call with GAMer's other defaults. One copy for the test that holds
// 2JHO to issue 21's targets (test_gamer_recipe.cpp) and the benchmark that prints its table
// (bench_gamer_recipe).
#include "gamer/conditioning/coarsen.h"
#include "gamer/conditioning/smooth.h"

namespace gamer::testing {

inline void run_gamer_recipe(SurfaceMesh& m) {
  auto smooth = [&](int iterations) {
    SmoothOptions o;
    o.iterations = iterations;
    o.preserve_ridges = true;
    smooth_surface(m, o);
  };
  smooth(5);
  for (int round = 0; round < 5; ++round) {
    CoarsenDenseOptions dense;
    dense.rate = 2;
    dense.iterations = 3;
    coarsen_dense(m, dense);
    CoarsenFlatOptions flat;
    flat.rate = 0.1;
    flat.iterations = 3;
    coarsen_flat(m, flat);
    smooth(3);
  }
  smooth(10);
}

}  // namespace gamer::testing
