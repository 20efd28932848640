#include <cmath>
#include <nlohmann/json.hpp>

#include "vigil/host/commands.hpp"
#include "vigil/host/site_file.hpp"
#include "vigil/maps/fire_risk.hpp"
#include "vigil/storage/map_store.hpp"
#include "vigil/storage/preset_layers.hpp"

namespace vigil::host {
namespace {

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

int maps_query(const MapsQueryArgs& args, std::ostream& out) {
  auto store = storage::MapStore::open_read_only(args.db_path);
  const auto maps = storage::preset_maps_from_layers(
      store.read_layers(args.camera_id, args.preset_id, storage::kGeometryKind));
  if (args.u < 0 || args.v < 0 || args.u >= maps.width_px || args.v >= maps.height_px)
    throw ConfigError("pixel " + std::to_string(args.u) + "," + std::to_string(args.v) +
                      " is outside the " + std::to_string(maps.width_px) + "x" +
                      std::to_string(maps.height_px) + " image");
  const std::size_t i = maps.index(args.u, args.v);
  nlohmann::json j;
  j["camera"] = args.camera_id;
  j["preset"] = args.preset_id;
  j["u"] = args.u;
  j["v"] = args.v;
  j["class"] = maps::to_string(maps.pixel_class[i]);
  j["lat"] = number_or_null(maps.lat_deg[i]);
  j["lon"] = number_or_null(maps.lon_deg[i]);
  j["elevation_m"] = number_or_null(maps.elevation_m[i]);
  j["distance_m"] = number_or_null(maps.distance_m[i]);
  j["coverage_m2"] = number_or_null(maps.coverage_m2[i]);
  // The fire risk index, when `vigil risk build` has run for this preset.
  j["fri"] = nullptr;
  j["fri_class"] = nullptr;
  if (store.latest_set(args.camera_id, args.preset_id, storage::kFireRiskKind)) {
    const auto fri = storage::fire_risk_from_layers(
        store.read_layers(args.camera_id, args.preset_id, storage::kFireRiskKind), maps.width_px,
        maps.height_px);
    if (std::isfinite(fri[i])) {
      j["fri"] = fri[i];
      j["fri_class"] = maps::to_string(maps::fri_class(fri[i]));
    }
  }
  out << j.dump() << "\n";
  return 0;
}

}  // namespace vigil::host
