#pragma once
// Schema migrations of the map store, applied in order; PRAGMA user_version holds the number
// of migrations applied. Never edit a released step: add one.

#include <array>

namespace vigil::storage::detail {

inline constexpr std::array<const char*, 2> kMigrations = {
    // 1: sites, cameras, presets, versioned layer sets
    R"sql(
CREATE TABLE sites (
  site_id TEXT PRIMARY KEY,
  lat_deg REAL NOT NULL, lon_deg REAL NOT NULL,
  ground_elevation_m REAL NOT NULL, mast_height_m REAL NOT NULL,
  refraction_k REAL NOT NULL, max_range_m REAL NOT NULL
);
CREATE TABLE cameras (
  camera_id TEXT PRIMARY KEY,
  site_id TEXT NOT NULL REFERENCES sites(site_id),
  width_px INTEGER NOT NULL, height_px INTEGER NOT NULL,
  fx_px REAL NOT NULL, fy_px REAL NOT NULL, cx_px REAL NOT NULL, cy_px REAL NOT NULL,
  k1 REAL NOT NULL, k2 REAL NOT NULL, p1 REAL NOT NULL, p2 REAL NOT NULL, k3 REAL NOT NULL
);
CREATE TABLE presets (
  camera_id TEXT NOT NULL REFERENCES cameras(camera_id),
  preset_id TEXT NOT NULL,
  pan_deg REAL NOT NULL, tilt_deg REAL NOT NULL, roll_deg REAL NOT NULL,
  fx_px REAL NOT NULL, fy_px REAL NOT NULL,
  calibration_hash TEXT NOT NULL,
  PRIMARY KEY (camera_id, preset_id)
);
CREATE TABLE layer_sets (
  set_id INTEGER PRIMARY KEY,
  camera_id TEXT NOT NULL, preset_id TEXT NOT NULL,
  kind TEXT NOT NULL,
  version INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  dem_source TEXT NOT NULL,
  calibration_hash TEXT NOT NULL,
  width_px INTEGER NOT NULL, height_px INTEGER NOT NULL,
  UNIQUE (camera_id, preset_id, kind, version),
  FOREIGN KEY (camera_id, preset_id) REFERENCES presets(camera_id, preset_id)
);
CREATE TABLE layers (
  set_id INTEGER NOT NULL REFERENCES layer_sets(set_id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  encoding TEXT NOT NULL,
  stored_bytes INTEGER NOT NULL,
  checksum TEXT NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY (set_id, name)
);
)sql",
    // 2: site-level rasters (the static fire risk index), and a JSON note per layer set
    R"sql(
ALTER TABLE layer_sets ADD COLUMN info TEXT NOT NULL DEFAULT '{}';
CREATE TABLE site_rasters (
  raster_id INTEGER PRIMARY KEY,
  site_id TEXT NOT NULL REFERENCES sites(site_id),
  name TEXT NOT NULL,
  version INTEGER NOT NULL,
  created_at TEXT NOT NULL,
  source TEXT NOT NULL,
  lat0_deg REAL NOT NULL, lon0_deg REAL NOT NULL, dlat_deg REAL NOT NULL, dlon_deg REAL NOT NULL,
  UNIQUE (site_id, name, version)
);
CREATE TABLE site_raster_layers (
  raster_id INTEGER NOT NULL REFERENCES site_rasters(raster_id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  encoding TEXT NOT NULL,
  stored_bytes INTEGER NOT NULL,
  checksum TEXT NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY (raster_id, name)
);
)sql",
};

}  // namespace vigil::storage::detail
