#pragma once
// Host only: the static fire risk index of a site from GIS layers read through GDAL/OGR.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vigil/maps/fire_risk.hpp"

namespace vigil::maps {

struct FireRiskLayers {
  std::optional<std::string> fuel_raster;  // classes; hazard by `fuel_hazard`
  std::map<long, double> fuel_hazard;      // class -> hazard in [0, 1]
  std::vector<std::string> dem_paths;      // slope, aspect, elevation
  std::optional<std::string> roads;        // vectors (any OGR format); distance to the nearest
  std::optional<std::string> settlements;
  std::optional<std::string> fire_history;  // points (or any geometry: its vertices)
  double history_bandwidth_m = 1500.0;
  double resolution_m = 60.0;  // cell size of the static index
  FireRiskModel model;
};

// The static index around a site, out to `range_m`, as a geographic raster; `flags` holds per
// cell the bits (1 << RiskInput) of the layers that had no data there and took their default.
// Throws InputError naming the file on unreadable inputs or fuel classes missing from the table.
GeoRaster build_static_fire_risk(const FireRiskLayers& layers, double site_lat_deg,
                                 double site_lon_deg, double range_m);

}  // namespace vigil::maps
