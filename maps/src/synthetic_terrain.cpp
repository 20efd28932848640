#include "vigil/maps/synthetic_terrain.hpp"

#include "vigil/maps/noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace vigil::maps {
namespace {

double gauss(double d, double width) {
  return std::exp(-0.5 * (d / width) * (d / width));
}

constexpr double kDefaultHalfExtentM = 1999 * 30.0 / 2;

// Land cover from height, slope, aspect and noise; a town, roads and past fires around it.
void add_land_cover(SyntheticTerrain& t, std::uint64_t seed) {
  const auto& s = t.spec;
  const SyntheticLayout& L = t.layout;
  const double half_w = (s.cols - 1) * s.spacing_m / 2, half_h = (s.rows - 1) * s.spacing_m / 2;
  t.fuel.assign(t.heights_m.size(), std::uint8_t(SyntheticFuel::pine_forest));
  auto h = [&](int c, int r) {
    return double(t.heights_m[std::size_t(std::clamp(r, 0, s.rows - 1)) * s.cols +
                              std::clamp(c, 0, s.cols - 1)]);
  };
  for (int r = 0; r < s.rows; ++r) {
    for (int c = 0; c < s.cols; ++c) {
      const std::size_t i = std::size_t(r) * s.cols + c;
      const double east = c * s.spacing_m - half_w, north = half_h - r * s.spacing_m;
      const double de = (h(c + 1, r) - h(c - 1, r)) / (2 * s.spacing_m);
      const double dn = (h(c, r - 1) - h(c, r + 1)) / (2 * s.spacing_m);
      const double slope_deg = std::atan(std::hypot(de, dn)) * 180 / M_PI;
      const bool faces_south = dn > 0.02;  // terrain rising to the north faces south
      const double noise = fbm(seed + 51, east / 1500.0, north / 1500.0, 4);
      SyntheticFuel f = SyntheticFuel::pine_forest;
      if (t.water[i])
        f = SyntheticFuel::water;
      else if (std::hypot(east - L.town_east_m, north - L.town_north_m) < L.town_radius_m)
        f = SyntheticFuel::urban;
      else if (h(c, r) > 1250 || slope_deg > 38)
        f = SyntheticFuel::bare_rock;
      else if (slope_deg < 4 && h(c, r) < 420)
        f = SyntheticFuel::farmland;
      else if (noise > 0.35)
        f = SyntheticFuel::grassland;
      else if (faces_south && h(c, r) < 900)
        f = SyntheticFuel::maquis;
      t.fuel[i] = std::uint8_t(f);
    }
  }
  // Roads: along the lake's southern shore, from the town up the mast hill, north over the low
  // ridge.
  const Eigen::Vector2d town(L.town_east_m, L.town_north_m),
      mast(L.mast_hill_east_m, L.mast_hill_north_m);
  t.roads.push_back({{-half_w * 0.9, L.lake_north_m - 1.4 * L.lake_radius_m},
                     town,
                     {half_w * 0.9, L.town_north_m - 800}});
  t.roads.push_back({town, (town + mast) / 2 + Eigen::Vector2d(700, 0), mast});
  t.roads.push_back({town,
                     {L.town_east_m + 1500, L.low_ridge_north_m},
                     {L.town_east_m + 2500, L.high_ridge_north_m - 3000}});
  for (int k = 0; k < 24; ++k) {
    const double a = 2 * M_PI * k / 24.0;
    t.town_outline.push_back(town + L.town_radius_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  // Past fires: a handful on the hills around, placed by the seed.
  for (int k = 0; k < 12; ++k) {
    const double u = double(mix(seed + 100 + std::uint64_t(k)) >> 11) / double(1ULL << 53);
    const double v = double(mix(seed + 200 + std::uint64_t(k)) >> 11) / double(1ULL << 53);
    t.past_fires.push_back(
        {(u - 0.5) * 1.2 * half_w,
         L.mast_hill_north_m * 0.5 + v * (L.high_ridge_north_m - L.mast_hill_north_m * 0.5)});
  }
}

}  // namespace

SyntheticLayout SyntheticLayout::scaled(double f) const {
  SyntheticLayout s = *this;
  for (double* v : {&s.mast_hill_east_m, &s.mast_hill_north_m, &s.lake_east_m, &s.lake_north_m,
                    &s.lake_radius_m, &s.low_ridge_north_m, &s.high_ridge_north_m})
    *v *= f;
  return s;
}

SyntheticTerrain generate_synthetic_terrain(const SyntheticTerrainSpec& spec) {
  const double half_extent_m = (std::min(spec.cols, spec.rows) - 1) * spec.spacing_m / 2;
  SyntheticTerrain t;
  t.spec = spec;
  t.layout = SyntheticLayout{}.scaled(half_extent_m / kDefaultHalfExtentM);
  const SyntheticLayout& L = t.layout;
  t.heights_m.resize(std::size_t(spec.cols) * spec.rows);
  t.water.assign(t.heights_m.size(), 0);
  const double half_w = (spec.cols - 1) * spec.spacing_m / 2,
               half_h = (spec.rows - 1) * spec.spacing_m / 2;
  const std::uint64_t seed = mix(spec.seed);

#pragma omp parallel for schedule(static)
  for (int row = 0; row < spec.rows; ++row) {
    const double north = half_h - row * spec.spacing_m;
    for (int col = 0; col < spec.cols; ++col) {
      const double east = col * spec.spacing_m - half_w;
      const double rough = fbm(seed, east / 6000.0, north / 6000.0, 7);
      // Ridged noise: sharp crests and gullies a few kilometres apart, as in real hills.
      const double ridged = 1.0 - std::abs(fbm(seed + 5, east / 2500.0, north / 2500.0, 5));
      // Ridges wander north and south by a few hundred metres and vary in height.
      const double wander = 600.0 * fbm(seed + 11, east / 9000.0, 0.5, 3);
      double h = 320.0 + 160.0 * rough + 140.0 * ridged * ridged;
      h += (950.0 + 300.0 * fbm(seed + 21, east / 7000.0, 1.5, 3)) *
           gauss(north - L.high_ridge_north_m - wander, 2500.0);
      h += (330.0 + 120.0 * fbm(seed + 31, east / 4000.0, 2.5, 3)) *
           gauss(north - L.low_ridge_north_m - 0.5 * wander, 900.0);
      h +=
          420.0 * gauss(std::hypot(east - L.mast_hill_east_m, north - L.mast_hill_north_m), 1800.0);
      // A basin around the lake; the lake itself is flat water.
      const double lake_d = std::hypot(east - L.lake_east_m, north - L.lake_north_m);
      const double shore =
          L.lake_radius_m * (1.0 + 0.25 * fbm(seed + 41, east / 2500.0, north / 2500.0, 3));
      h -= 220.0 * gauss(lake_d, L.lake_radius_m * 1.2);
      const std::size_t i = std::size_t(row) * spec.cols + col;
      if (lake_d < shore) {
        h = L.lake_level_m;
        t.water[i] = 1;
      } else if (lake_d < 2.0 * shore) {  // shores rise from the water, never below it
        h = std::max(h, L.lake_level_m + 1.0 + 40.0 * (lake_d - shore) / L.lake_radius_m);
      }
      t.heights_m[i] = float(h);
    }
  }
  // The mast stands on the summit: the highest post within 600 m of the hill's centre. Where a
  // noise crest rises next to the hill's centre, a mast at the centre would look into the crest
  // (seed 2 did: every preset saw only the first 300 m and beyond 12 km).
  const double search_m = 600.0;
  double best_h = -1e300;
  double best_east = L.mast_hill_east_m, best_north = L.mast_hill_north_m;
  for (int row = 0; row < spec.rows; ++row)
    for (int col = 0; col < spec.cols; ++col) {
      const double north = half_h - row * spec.spacing_m, east = col * spec.spacing_m - half_w;
      if (std::hypot(east - L.mast_hill_east_m, north - L.mast_hill_north_m) > search_m) continue;
      const double h = t.heights_m[std::size_t(row) * spec.cols + col];
      if (h > best_h) {
        best_h = h;
        best_east = east;
        best_north = north;
      }
    }
  t.layout.mast_hill_east_m = best_east;
  t.layout.mast_hill_north_m = best_north;
  add_land_cover(t, seed);
  return t;
}

}  // namespace vigil::maps
