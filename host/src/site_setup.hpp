#pragma once
// A site file with its terrain loaded and its camera height checked: what `maps build` and
// `sim` both start from.

#include <optional>
#include <string>
#include <vector>

#include "vigil/host/site_file.hpp"
#include "vigil/maps/site_terrain.hpp"

namespace vigil::host {

struct LoadedSite {
  SiteConfig config;
  maps::SiteTerrain terrain;
  double ground_m = 0, camera_z_m = 0;
  double load_s = 0;
};

// Throws ConfigError / InputError naming the file (camera below the DEM surface, site outside
// every DEM, unreadable DEM).
LoadedSite load_site(SiteConfig site, const std::vector<std::string>& dem_paths,
                     const std::optional<std::string>& water_override);

}  // namespace vigil::host
