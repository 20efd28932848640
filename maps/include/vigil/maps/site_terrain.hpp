#pragma once
// Everything about a site's terrain that every preset of every camera there shares.

#include <cstdint>
#include <string>
#include <vector>

#include "vigil/maps/geodesy.hpp"
#include "vigil/maps/height_field.hpp"
#include "vigil/maps/terrain_model.hpp"

namespace vigil::maps {

struct SiteTerrain {
  LocalFrame frame;
  TerrainModel model;
  GridLattice geodetic;             // (lat_deg, lon_deg) of any local (east, north)
  std::vector<std::uint8_t> water;  // per post of the grid, 1 = water; empty when unknown
  std::string dem_source;           // where the heights came from, for the map store

  bool is_water(double east_m, double north_m) const;
};

// A flat-earth site over an in-memory grid, for tests and synthetic scenes whose geodetic
// position does not matter: the lattice maps the frame exactly through GeographicLib.
SiteTerrain make_site_terrain(double lat_deg, double lon_deg, HeightField raw,
                              const EarthModel& earth, std::string dem_source);

}  // namespace vigil::maps
