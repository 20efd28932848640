#include "vigil/storage/preset_layers.hpp"

#include <algorithm>

#include "vigil/storage/sqlite.hpp"

namespace vigil::storage {
namespace {

template <typename T>
std::vector<T>& find_values(std::vector<Layer>& layers, const char* name, int w, int h) {
  const auto it =
      std::find_if(layers.begin(), layers.end(), [&](const Layer& l) { return l.name == name; });
  if (it == layers.end()) throw StorageError(std::string("layer '") + name + "' is missing");
  auto* values = std::get_if<std::vector<T>>(&it->values);
  if (!values) throw StorageError(std::string("layer '") + name + "' has the wrong value type");
  if (it->width_px != w || it->height_px != h)
    throw StorageError(std::string("layer '") + name + "' differs in size from the others");
  return *values;
}

}  // namespace

std::vector<Layer> geometry_layers(const maps::PresetMaps& m) {
  const int w = m.width_px, h = m.height_px;
  std::vector<std::uint8_t> classes(m.pixel_class.size());
  std::transform(m.pixel_class.begin(), m.pixel_class.end(), classes.begin(),
                 [](maps::PixelClass c) { return std::uint8_t(c); });
  std::vector<Layer> layers;
  layers.push_back({"class", w, h, std::move(classes), Encoding::exact()});
  layers.push_back({"lat", w, h, m.lat_deg, Encoding::linear_step(kLatLonStepDeg)});
  layers.push_back({"lon", w, h, m.lon_deg, Encoding::linear_step(kLatLonStepDeg)});
  layers.push_back({"elevation", w, h, m.elevation_m, Encoding::linear_step(kElevationStepM)});
  layers.push_back({"distance", w, h, m.distance_m, Encoding::log_step(kDistanceLogStep)});
  layers.push_back({"coverage", w, h, m.coverage_m2, Encoding::log_step(kCoverageLogStep)});
  return layers;
}

maps::PresetMaps preset_maps_from_layers(std::vector<Layer> layers) {
  const auto cls =
      std::find_if(layers.begin(), layers.end(), [](const Layer& l) { return l.name == "class"; });
  if (cls == layers.end()) throw StorageError("geometry layer 'class' is missing");
  maps::PresetMaps m;
  m.width_px = cls->width_px;
  m.height_px = cls->height_px;
  const auto& classes = find_values<std::uint8_t>(layers, "class", m.width_px, m.height_px);
  m.pixel_class.resize(classes.size());
  for (std::size_t i = 0; i < classes.size(); ++i) {
    if (classes[i] > std::uint8_t(maps::PixelClass::water))
      throw StorageError("geometry layer 'class' holds an unknown class " +
                         std::to_string(classes[i]));
    m.pixel_class[i] = maps::PixelClass(classes[i]);
  }
  m.lat_deg = std::move(find_values<double>(layers, "lat", m.width_px, m.height_px));
  m.lon_deg = std::move(find_values<double>(layers, "lon", m.width_px, m.height_px));
  m.elevation_m = std::move(find_values<float>(layers, "elevation", m.width_px, m.height_px));
  m.distance_m = std::move(find_values<float>(layers, "distance", m.width_px, m.height_px));
  m.coverage_m2 = std::move(find_values<float>(layers, "coverage", m.width_px, m.height_px));
  return m;
}

}  // namespace vigil::storage

namespace vigil::storage {

std::vector<Layer> fire_risk_layers(const std::vector<float>& fri, int w, int h) {
  return {{"fri", w, h, fri, Encoding::linear_step(kFireRiskStep)}};
}

std::vector<float> fire_risk_from_layers(std::vector<Layer> layers, int w, int h) {
  return std::move(find_values<float>(layers, "fri", w, h));
}

std::vector<Layer> geo_raster_layers(const maps::GeoRaster& r) {
  return {{"value", r.cols, r.rows, r.values, Encoding::linear_step(kFireRiskStep)},
          {"flags", r.cols, r.rows, r.flags, Encoding::exact()}};
}

maps::GeoRaster geo_raster_from_layers(const SiteRasterInfo& info, std::vector<Layer> layers) {
  const auto value =
      std::find_if(layers.begin(), layers.end(), [](const Layer& l) { return l.name == "value"; });
  if (value == layers.end())
    throw StorageError("site raster '" + info.name + "' has no 'value' layer");
  maps::GeoRaster r;
  r.lat0_deg = info.lat0_deg;
  r.lon0_deg = info.lon0_deg;
  r.dlat_deg = info.dlat_deg;
  r.dlon_deg = info.dlon_deg;
  r.cols = value->width_px;
  r.rows = value->height_px;
  r.values = std::move(find_values<float>(layers, "value", r.cols, r.rows));
  r.flags = std::move(find_values<std::uint8_t>(layers, "flags", r.cols, r.rows));
  return r;
}

}  // namespace vigil::storage
