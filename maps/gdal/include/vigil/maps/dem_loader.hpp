#pragma once
// Host only: builds a site's terrain from DEM files read through GDAL (SRTM .hgt, GeoTIFF,
// any raster and CRS GDAL knows; several tiles mosaicked in the order given; no-data explicit).

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "vigil/maps/site_terrain.hpp"

namespace vigil::maps {

// A problem with an input file; what() names the file and the reason.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TerrainLoadOptions {
  double max_range_m = 40000.0;
  EarthModel earth;             // radius is replaced by the Gaussian radius at the site
  double grid_spacing_m = 0.0;  // 0: the finest DEM's native post spacing, within limits
  std::optional<std::string> water_raster;  // non-zero cells are water
};

// Heights on a camera-centred grid covering the range circle. Posts outside every DEM, or on
// no-data, are no-data: rays reaching them are "beyond". Throws InputError when a file cannot
// be read or the site lies outside every DEM.
SiteTerrain load_site_terrain(const std::vector<std::string>& dem_paths, double site_lat_deg,
                              double site_lon_deg, const TerrainLoadOptions& options);

}  // namespace vigil::maps
