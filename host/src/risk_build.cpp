// vigil risk build / update: the per-preset fire risk index layer from the stored ground points.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>

#include "clock.hpp"
#include "vigil/host/commands.hpp"
#include "vigil/host/fire_risk_refresh.hpp"
#include "vigil/host/risk_layers_file.hpp"
#include "vigil/host/site_file.hpp"
#include "vigil/host/weather_csv.hpp"
#include "vigil/storage/map_store.hpp"
#include "vigil/storage/preset_layers.hpp"

namespace vigil::host {
namespace {

using Clock = std::chrono::steady_clock;

// What a ground pixel outside the static raster gets: every layer at its default.
float outside_value(const maps::FireRiskModel& model, double factor) {
  maps::RiskCell nothing{};
  for (double& v : nothing.values)
    v = std::numeric_limits<double>::quiet_NaN();
  return float(std::clamp(maps::static_fire_risk(nothing, model) * factor, 0.0, 1.0));
}

maps::GeoRaster static_index(storage::MapStore& store, const RiskLayersConfig& config,
                             const storage::SiteRecord& site, bool reuse, std::ostream& out) {
  if (reuse) {
    if (auto stored = store.read_site_raster(site.site_id, storage::kStaticRiskRaster);
        stored && stored->first.source == config.content_hash) {
      out << "site " << site.site_id << ": static fire risk index v" << stored->first.version
          << " reused (layers unchanged)\n";
      return storage::geo_raster_from_layers(stored->first, std::move(stored->second));
    }
    out << "site " << site.site_id
        << ": the layers changed since the stored static index; rebuilding it\n";
  }
  const auto t0 = Clock::now();
  maps::GeoRaster raster =
      maps::build_static_fire_risk(config.layers, site.lat_deg, site.lon_deg, site.max_range_m);
  storage::SiteRasterInfo info{site.site_id,
                               storage::kStaticRiskRaster,
                               0,
                               "",
                               config.content_hash,
                               raster.lat0_deg,
                               raster.lon0_deg,
                               raster.dlat_deg,
                               raster.dlon_deg};
  storage::WriteOptions write;
  write.created_at_utc = utc_now_iso8601();
  const auto version = store.write_site_raster(info, storage::geo_raster_layers(raster), write);
  out << "site " << site.site_id << ": static fire risk index v" << version << ", " << raster.cols
      << " x " << raster.rows << " cells at " << config.layers.resolution_m << " m ("
      << std::chrono::duration<double>(Clock::now() - t0).count() << " s)\n";
  return raster;
}

}  // namespace

FriRefresh refresh_preset_fri(storage::MapStore& store, const storage::PresetRecord& preset,
                              const maps::GeoRaster& static_index, double factor, float outside,
                              const std::string& info_json, const std::string& created_at_utc,
                              const std::string& source) {
  auto geometry = store.read_layers(preset.camera_id, preset.preset_id, storage::kGeometryKind,
                                    {"class", "lat", "lon"});
  maps::PresetMaps ground;
  for (auto& l : geometry) {
    ground.width_px = l.width_px;
    ground.height_px = l.height_px;
    if (l.name == "class") {
      const auto& c = std::get<std::vector<std::uint8_t>>(l.values);
      ground.pixel_class.resize(c.size());
      std::transform(c.begin(), c.end(), ground.pixel_class.begin(),
                     [](std::uint8_t v) { return maps::PixelClass(v); });
    } else {
      (l.name == "lat" ? ground.lat_deg : ground.lon_deg) =
          std::move(std::get<std::vector<double>>(l.values));
    }
  }
  FriRefresh out{maps::sample_fire_risk(ground, static_index, factor, outside), ground.width_px,
                 ground.height_px};
  nlohmann::json info = nlohmann::json::parse(info_json);
  info["outside_pixels"] = out.sampling.outside;
  for (int k = 0; k < maps::kRiskInputs; ++k)
    info["defaulted_pixels"][maps::to_string(maps::RiskInput(k))] = out.sampling.defaulted[k];
  storage::WriteOptions write;
  write.created_at_utc = created_at_utc;
  write.dem_source = source;
  write.info = info.dump();
  write.zstd_level = 3;  // refreshed twice a day for every preset: fast compression matters more
  const auto camera = *store.camera(preset.camera_id);
  const auto site = *store.site(camera.site_id);
  store.write_layer_set(
      site, camera, preset, storage::kFireRiskKind,
      storage::fire_risk_layers(out.sampling.fri, ground.width_px, ground.height_px), write);
  return out;
}

int risk_build(const RiskBuildArgs& args, std::ostream& out) {
  const RiskLayersConfig config = parse_risk_layers_file(args.layers_path);
  const WeatherTable weather = read_weather_csv(args.weather_path);
  const maps::FwiConstants constants = parse_fwi_constants(args.constants);
  auto store = storage::MapStore::open(args.db_path);
  const auto presets = store.presets();
  if (presets.empty())
    throw ConfigError(args.db_path + ": no presets; run `vigil maps build` first");

  // Presets by site: the static index and the day's FWI belong to a site.
  std::map<std::string, std::vector<storage::PresetRecord>> by_site;
  for (const auto& p : presets)
    by_site[store.camera(p.camera_id)->site_id].push_back(p);
  out << std::fixed;
  for (const auto& [site_id, site_presets] : by_site) {
    const storage::SiteRecord site = *store.site(site_id);
    FwiRunOptions fwi_options;
    fwi_options.lat_deg = site.lat_deg;
    fwi_options.constants = constants;
    const maps::FwiDay today = run_fwi(weather, fwi_options).back();
    const auto& last = weather.rows.back();
    const double factor = maps::weather_factor(today.fwi, config.weather);
    const char* danger = maps::to_string(maps::effis_danger_class(today.fwi));
    out << std::setprecision(1) << "site " << site_id << ": weather of " << last.year << "-"
        << last.month << "-" << last.day << ": FWI " << today.fwi << " (" << danger
        << "), weather factor " << std::setprecision(2) << factor << "\n";
    const maps::GeoRaster raster = static_index(store, config, site, args.update, out);

    for (const auto& preset : site_presets) {
      const auto t0 = Clock::now();
      nlohmann::json info = {
          {"fwi", today.fwi},
          {"danger_class", danger},
          {"weather_factor", factor},
          {"weather_date", std::to_string(last.year) + "-" + std::to_string(last.month) + "-" +
                               std::to_string(last.day)},
          {"layers_hash", config.content_hash}};
      const FriRefresh refreshed = refresh_preset_fri(store, preset, raster, factor,
                                                      outside_value(config.layers.model, factor),
                                                      info.dump(), utc_now_iso8601(), config.path);
      const maps::FriSampling& fri = refreshed.sampling;
      std::size_t classes[5] = {}, ground_pixels = 0;
      double sum = 0;
      for (float v : fri.fri)
        if (!std::isnan(v)) {
          ++classes[int(maps::fri_class(v))];
          ++ground_pixels;
          sum += v;
        }
      out << std::setprecision(3) << "  " << preset.camera_id << "/" << preset.preset_id
          << ": FRI mean " << (ground_pixels ? sum / double(ground_pixels) : 0.0)
          << std::setprecision(1) << "; classes";
      for (int c = 0; c < 5; ++c)
        out << " " << maps::to_string(maps::RiskClass(c)) << " "
            << (ground_pixels ? 100.0 * double(classes[c]) / double(ground_pixels) : 0.0) << " %";
      out << "\n    outside the layers: " << fri.outside << " px; defaulted:";
      for (int k = 0; k < maps::kRiskInputs; ++k)
        if (config.layers.model.weights[k] > 0)
          out << " " << maps::to_string(maps::RiskInput(k)) << " " << fri.defaulted[k] << " px";
      out << std::setprecision(3) << "; "
          << std::chrono::duration<double>(Clock::now() - t0).count() << " s\n";
    }
  }
  return 0;
}

}  // namespace vigil::host
