#pragma once
// The site file (TOML, docs/SITE_FILE.md): where the mast stands, its cameras and presets.
// Parsed once at the edge; every error names the file, the line and the field.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "vigil/maps/camera.hpp"

namespace vigil::host {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PresetConfig {
  std::string id;
  maps::Orientation orientation;
  std::optional<double> fx_px, fy_px;  // zoom override
};

struct CameraConfig {
  std::string id;
  maps::Intrinsics intrinsics;
  std::vector<PresetConfig> presets;

  // The preset's intrinsics: the camera's, with the preset's focal lengths where it has them.
  maps::Intrinsics intrinsics_for(const PresetConfig& preset) const;
};

struct SiteConfig {
  std::string path;  // the file it came from
  std::string id;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  std::optional<double> ground_elevation_m;  // sampled from the DEM when absent
  double mast_height_m = 0.0;
  double refraction_k = 0.13;
  double max_range_m = 40000.0;
  double grid_spacing_m = 0.0;              // 0 = from the DEM's resolution
  std::optional<std::string> water_raster;  // relative paths are relative to the site file
  std::vector<CameraConfig> cameras;
};

SiteConfig parse_site_file(const std::string& path);
SiteConfig parse_site_text(const std::string& text, const std::string& path_for_messages);

}  // namespace vigil::host
