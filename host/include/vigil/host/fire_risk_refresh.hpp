#pragma once
// The per-preset step of `vigil risk build` / `risk update`: resample a site's static fire risk
// index through a preset's stored ground points and store the preset's FRI layer. No ray casting.

#include <string>

#include "vigil/maps/fire_risk.hpp"
#include "vigil/storage/map_store.hpp"

namespace vigil::host {

struct FriRefresh {
  maps::FriSampling sampling;
  int width_px = 0, height_px = 0;
};

// `info` is stored with the new set (JSON); `created_at_utc` and `source` as for any set.
FriRefresh refresh_preset_fri(storage::MapStore& store, const storage::PresetRecord& preset,
                              const maps::GeoRaster& static_index, double weather_factor,
                              float outside_value, const std::string& info_json,
                              const std::string& created_at_utc, const std::string& source);

}  // namespace vigil::host
