#pragma once
// Timing helpers shared by the benchmarks.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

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

// The DEM to benchmark on: the first argument, else the shared SRTM tile; nullopt (and a
// SKIPPED line) when it is absent.
inline std::optional<std::string> benchmark_dem(int argc, char** argv) {
  const std::string dem =
      argc > 1 ? argv[1] : std::string(VIGIL_SHARED_DATA_DIR) + "/dem/N47E009.hgt";
  if (std::filesystem::exists(dem)) return dem;
  std::fprintf(stderr, "SKIPPED: %s is absent\n", dem.c_str());
  return std::nullopt;
}

}  // namespace vigil::bench
