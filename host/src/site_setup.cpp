#include "site_setup.hpp"

#include <chrono>
#include <sstream>

#include "vigil/maps/dem_loader.hpp"

namespace vigil::host {
namespace {
// A camera standing less than this below the DEM surface at its own site is taken as a DEM
// resolution effect (a summit smoothed by the grid) and accepted.
constexpr double kUndergroundToleranceM = 0.5;
}  // namespace

LoadedSite load_site(SiteConfig site, const std::vector<std::string>& dem_paths,
                     const std::optional<std::string>& water_override) {
  const auto water = water_override ? water_override : site.water_raster;
  maps::TerrainLoadOptions load;
  load.max_range_m = site.max_range_m;
  load.earth.refraction_k = site.refraction_k;
  load.grid_spacing_m = site.grid_spacing_m;
  load.water_raster = water;
  const auto t0 = std::chrono::steady_clock::now();
  maps::SiteTerrain terrain = maps::load_site_terrain(dem_paths, site.lat_deg, site.lon_deg, load);
  const double load_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The grid is centred on the site: its surface there is the DEM's (load_site_terrain has
  // already refused a site outside every DEM), so the DEMs are not opened a second time.
  const double surface_m = terrain.model.raw().bilinear(0.0, 0.0);
  const double ground_m = site.ground_elevation_m.value_or(surface_m);
  const double camera_z = ground_m + site.mast_height_m;
  if (camera_z < surface_m - kUndergroundToleranceM) {
    std::ostringstream s;
    s << site.path << ": the camera (ground_elevation_m " << ground_m << " + mast_height_m "
      << site.mast_height_m << " = " << camera_z << " m) is below the DEM surface at the site ("
      << surface_m << " m)";
    throw ConfigError(s.str());
  }
  return LoadedSite{std::move(site), std::move(terrain), ground_m, camera_z, load_s};
}

}  // namespace vigil::host
