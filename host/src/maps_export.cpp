#include <algorithm>
#include <cmath>
#include <filesystem>

#include "vigil/host/commands.hpp"
#include "vigil/host/site_file.hpp"
#include "vigil/maps/fire_risk.hpp"
#include "vigil/maps/raster_io.hpp"
#include "vigil/storage/map_store.hpp"
#include "vigil/storage/preset_layers.hpp"

namespace vigil::host {
namespace {

// The paper's Fig. 5 preview: grey level grows with the value. Values are stretched between
// their 1st and 99th percentiles (distance and coverage on a log scale: they span decades) into
// 1..255; pixels without a value are 0.
std::vector<std::uint8_t> grey_preview(const std::vector<double>& values, bool log_scale) {
  std::vector<double> valid;
  for (double v : values)
    if (std::isfinite(v) && (!log_scale || v > 0)) valid.push_back(log_scale ? std::log(v) : v);
  std::vector<std::uint8_t> grey(values.size(), 0);
  if (valid.empty()) return grey;
  std::sort(valid.begin(), valid.end());
  const double lo = valid[valid.size() / 100], hi = valid[valid.size() - 1 - valid.size() / 100];
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || (log_scale && !(values[i] > 0))) continue;
    const double x = log_scale ? std::log(values[i]) : values[i];
    const double t = hi > lo ? std::clamp((x - lo) / (hi - lo), 0.0, 1.0) : 1.0;
    grey[i] = std::uint8_t(1 + std::lround(t * 254));
  }
  return grey;
}

std::uint8_t class_grey(maps::PixelClass c) {
  switch (c) {
    case maps::PixelClass::terrain:
      return 128;
    case maps::PixelClass::water:
      return 64;
    case maps::PixelClass::sky:
      return 255;
    case maps::PixelClass::beyond:
      return 0;
  }
  return 0;
}

}  // namespace

int maps_export(const MapsExportArgs& args, std::ostream& out) {
  static const std::vector<std::string> kLayers = {"distance", "coverage",  "class", "lat",
                                                   "lon",      "elevation", "fri"};
  if (std::find(kLayers.begin(), kLayers.end(), args.layer) == kLayers.end())
    throw ConfigError("unknown layer '" + args.layer +
                      "' (distance, coverage, class, lat, lon, elevation, fri)");
  const std::string ext = std::filesystem::path(args.out_path).extension().string();
  if (ext != ".png" && ext != ".tif" && ext != ".tiff")
    throw ConfigError(args.out_path + ": the output must end in .png (preview) or .tif (values)");

  auto store = storage::MapStore::open_read_only(args.db_path);
  const auto maps = storage::preset_maps_from_layers(
      store.read_layers(args.camera_id, args.preset_id, storage::kGeometryKind));
  const std::size_t n = maps.pixel_class.size();
  std::vector<float> fri;
  if (args.layer == "fri")
    fri = storage::fire_risk_from_layers(
        store.read_layers(args.camera_id, args.preset_id, storage::kFireRiskKind), maps.width_px,
        maps.height_px);
  std::vector<double> values(n);
  auto copy = [&](const auto& source) { std::copy(source.begin(), source.end(), values.begin()); };
  if (args.layer == "distance") copy(maps.distance_m);
  if (args.layer == "coverage") copy(maps.coverage_m2);
  if (args.layer == "lat") copy(maps.lat_deg);
  if (args.layer == "lon") copy(maps.lon_deg);
  if (args.layer == "elevation") copy(maps.elevation_m);
  if (args.layer == "fri") copy(fri);
  if (args.layer == "class")
    std::transform(maps.pixel_class.begin(), maps.pixel_class.end(), values.begin(),
                   [](maps::PixelClass c) { return double(c); });
  if (ext == ".png") {
    std::vector<std::uint8_t> grey;
    if (args.layer == "class") {
      grey.resize(n);
      std::transform(maps.pixel_class.begin(), maps.pixel_class.end(), grey.begin(), class_grey);
    } else if (args.layer == "fri") {
      // The paper's Fig. 6b: darker = lower risk, on the index's own 0..1 scale (not stretched,
      // so that two days' previews compare).
      grey.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i)
        if (std::isfinite(values[i]))
          grey[i] = std::uint8_t(std::lround(std::clamp(values[i], 0.0, 1.0) * 255));
    } else {
      grey = grey_preview(values, args.layer == "coverage" || args.layer == "distance");
    }
    maps::write_grey_png(args.out_path, grey, maps.width_px, maps.height_px);
  } else {
    // float32 would round lat/lon to ~0.4 m; they are written as float64.
    if (args.layer == "lat" || args.layer == "lon") {
      maps::write_double_geotiff(args.out_path, values, maps.width_px, maps.height_px,
                                 std::nullopt);
    } else {
      const std::vector<float> floats(values.begin(), values.end());
      maps::write_float_geotiff(args.out_path, floats, maps.width_px, maps.height_px, std::nullopt);
    }
  }
  out << "wrote " << args.out_path << " (" << args.layer << ", " << maps.width_px << "x"
      << maps.height_px << ")\n";
  return 0;
}

}  // namespace vigil::host
