#include "vigil/maps/noise.hpp"

#include <cmath>

namespace vigil::maps {

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double lattice_value(std::uint64_t seed, long x, long y) {
  const std::uint64_t h =
      mix(seed ^ mix(std::uint64_t(x) * 0x632be59bd9b4e019ULL ^ std::uint64_t(y)));
  return double(h >> 11) / double(1ULL << 52) - 1.0;
}

double value_noise(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const long ix = long(fx), iy = long(fy);
  auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  const double a = fade(x - fx), b = fade(y - fy);
  const double v00 = lattice_value(seed, ix, iy), v10 = lattice_value(seed, ix + 1, iy);
  const double v01 = lattice_value(seed, ix, iy + 1), v11 = lattice_value(seed, ix + 1, iy + 1);
  return (v00 * (1 - a) + v10 * a) * (1 - b) + (v01 * (1 - a) + v11 * a) * b;
}

double fbm(std::uint64_t seed, double x, double y, int octaves) {
  double sum = 0, amplitude = 1, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * value_noise(seed + std::uint64_t(o) * 7919, x, y);
    norm += amplitude;
    amplitude *= 0.5;
    x *= 2.03;
    y *= 2.03;
  }
  return sum / norm;
}

}  // namespace vigil::maps
