#pragma once
// Deterministic hash-based noise (the same numbers on every platform: no std:: distributions).

#include <cstdint>

namespace vigil::maps {

std::uint64_t mix(std::uint64_t x);  // splitmix64 finaliser
// Uniform in [0, 1) from a seed and a counter.
inline double uniform(std::uint64_t seed, std::uint64_t counter) {
  return double(mix(seed ^ mix(counter)) >> 11) / double(1ULL << 53);
}
double lattice_value(std::uint64_t seed, long x, long y);         // in [-1, 1]
double value_noise(std::uint64_t seed, double x, double y);       // quintic-smoothed, [-1, 1]
double fbm(std::uint64_t seed, double x, double y, int octaves);  // normalised octaves, [-1, 1]

}  // namespace vigil::maps
