#pragma once
// A deterministic synthetic landscape for the demo and for machines without real DEMs:
// a hill for the mast, a lake in a basin, a low ridge hiding a valley, and a high ridge
// tens of kilometres away, on fractal noise. Same seed, same heights, on every platform
// (own integer hash, no std:: distributions).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vigil::maps {

struct SyntheticTerrainSpec {
  std::uint64_t seed = 1;
  int cols = 1600;
  int rows = 1600;
  double spacing_m = 30.0;
};

// Where the features stand, in metres from the grid centre (east, north), for the default
// 60 km square; a smaller or larger grid scales them with its extent.
struct SyntheticLayout {
  double mast_hill_east_m = 0.0, mast_hill_north_m = -10000.0;
  double lake_east_m = -5000.0, lake_north_m = -2000.0, lake_radius_m = 3500.0;
  double lake_level_m = 180.0;
  double low_ridge_north_m = 5000.0;
  double high_ridge_north_m = 15000.0;
  double town_east_m = 500.0, town_north_m = -4500.0, town_radius_m = 900.0;  // on the lake's shore

  SyntheticLayout scaled(double factor) const;
};

// Fuel classes of the synthetic land cover (a plainly synthetic sample, for the demo).
enum class SyntheticFuel : std::uint8_t {
  pine_forest = 1,
  maquis = 2,
  grassland = 3,
  farmland = 4,
  bare_rock = 5,
  urban = 6,
  water = 7
};

struct SyntheticTerrain {
  SyntheticTerrainSpec spec;
  SyntheticLayout layout;
  std::vector<float> heights_m;     // raster order: row 0 is the northernmost
  std::vector<std::uint8_t> water;  // 1 where the lake is
  std::vector<std::uint8_t> fuel;   // SyntheticFuel per post
  // Vector features in metres from the grid centre (east, north).
  std::vector<std::vector<Eigen::Vector2d>> roads;
  std::vector<Eigen::Vector2d> town_outline;
  std::vector<Eigen::Vector2d> past_fires;
};

SyntheticTerrain generate_synthetic_terrain(const SyntheticTerrainSpec& spec);

}  // namespace vigil::maps
