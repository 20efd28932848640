#pragma once
// Timing helpers shared by the benchmarks.

#include <algorithm>
#include <chrono>

namespace vigil::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The fastest of `runs` runs of f, in seconds: the least disturbed by the rest of the machine.
template <typename F>
double best_of(int runs, F&& f) {
  double best = 1e300;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, seconds_since(t0));
  }
  return best;
}

}  // namespace vigil::bench
