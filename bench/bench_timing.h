// The wall-clock timing the benchmarks share.
#pragma once

#include <algorithm>
#include <chrono>

namespace gamer_bench {

// The shortest wall time (seconds) of `runs` calls of f: on a shared machine the fastest run is
// the one least disturbed by other processes.
template <class F>
double best_of(int runs, F&& f) {
  double best = 1e30;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace gamer_bench
