#pragma once
// The GAMer-style conditioning pipeline that issue #3 holds the cell meshes to: smooth 10,
// coarsen dense x3, smooth 10, normal smooth. One copy for the tests (test_coarsen_pipeline.cpp,
// test_repair_intersections.cpp) and the benchmarks that print their tables (bench_pipeline,
// bench_repair), so that all of them measure the same recipe.
#include "gamer/conditioning/coarsen.h"
#include "gamer/conditioning/normal_smooth.h"
#include "gamer/conditioning/smooth.h"

namespace gamer::testing {

// Runs the pipeline on m in place; returns the coarsening's stats.
inline CoarsenStats run_cell_pipeline(SurfaceMesh& m) {
  SmoothOptions smooth10;
  smooth10.iterations = 10;
  smooth_surface(m, smooth10);
  CoarsenDenseOptions dense3;
  dense3.iterations = 3;
  const CoarsenStats coarsened = coarsen_dense(m, dense3);
  smooth_surface(m, smooth10);
  normal_smooth(m);
  return coarsened;
}

}  // namespace gamer::testing
