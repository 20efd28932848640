#pragma once
// Host only: writes a synthetic terrain as georeferenced GeoTIFFs (heights and a water mask).

#include <string>

#include "vigil/maps/synthetic_terrain.hpp"

namespace vigil::maps {

// The synthetic landscape is placed in UTM zone 33N (EPSG:32633), centred near Split,
// where the paper's cameras stand.
inline constexpr int kSyntheticEpsg = 32633;
inline constexpr double kSyntheticCentreEasting = 600000.0;
inline constexpr double kSyntheticCentreNorthing = 4815000.0;

struct SyntheticDatasetFiles {
  std::string dem_path;
  std::string water_path;
  // The plainly synthetic GIS sample for the fire risk index.
  std::string fuel_path, roads_path, settlements_path, fires_path;
  double mast_lat_deg = 0.0, mast_lon_deg = 0.0;  // top of the mast hill
};

// Writes DEM.tif and beside it DEM.water.tif, DEM.fuel.tif (SyntheticFuel classes) and
// DEM.roads.geojson, DEM.settlements.geojson, DEM.fires.geojson (WGS84). Throws InputError
// naming the file on failure.
SyntheticDatasetFiles write_synthetic_terrain(const SyntheticTerrain& terrain,
                                              const std::string& dem_path);

}  // namespace vigil::maps
