#include "vigil/host/risk_layers_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "toml_reader.hpp"
#include "vigil/storage/map_store.hpp"

namespace vigil::host {
namespace {

using maps::RiskInput;

// Reads an optional [name] table with the given reader body; unknown keys are errors.
template <typename Body>
void optional_table(const toml::table& root, const std::string& path, const std::string& name,
                    Body&& body) {
  const toml::node* node = root.get(name);
  if (!node) return;
  const auto* table = node->as_table();
  if (!table) TableReader(root, path, "").fail_at(node->source(), "'" + name + "' must be a table");
  TableReader r(*table, path, name);
  body(r, *table);
  r.reject_unknown_keys();
}

void read_weight(TableReader& r, const char* key, maps::FireRiskModel& m, RiskInput input) {
  if (auto w = r.optional_number(key, 0.0, 100.0)) m.weights[int(input)] = *w;
}

void read_default(TableReader& r, const char* key, maps::FireRiskModel& m, RiskInput input) {
  if (auto d = r.optional_number(key, 0.0, 1.0)) m.defaults[int(input)] = *d;
}

// Sizes and modification times of the inputs: a changed GIS file changes the hash.
std::string describe_file(const std::string& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  const auto time = std::filesystem::last_write_time(file, ec).time_since_epoch().count();
  return file + ":" + std::to_string(ec ? 0 : size) + ":" + std::to_string(ec ? 0 : time);
}

}  // namespace

RiskLayersConfig parse_risk_layers_text(const std::string& text, const std::string& path) {
  const toml::table root = parse_toml(text, path);
  RiskLayersConfig c;
  c.path = path;
  auto& L = c.layers;
  auto& m = L.model;
  for (auto& w : m.weights)
    w = 0.0;  // a layer counts only when the file names it

  optional_table(root, path, "fuel", [&](TableReader& r, const toml::table& t) {
    L.fuel_raster = r.optional_path("raster");
    if (!L.fuel_raster) r.require("raster");
    m.weights[int(RiskInput::fuel)] = 0.35;
    read_weight(r, "weight", m, RiskInput::fuel);
    read_default(r, "default", m, RiskInput::fuel);
    const toml::node* classes = r.find("hazard");
    const auto* table = classes ? classes->as_table() : nullptr;
    if (!table) r.fail_at(t.source(), "[fuel] needs a [fuel.hazard] table of class = hazard");
    for (const auto& [key, value] : *table) {
      long cls = 0;
      try {
        std::size_t used = 0;
        cls = std::stol(std::string(key.str()), &used);
        if (used != key.str().size()) throw std::invalid_argument("class");
      } catch (const std::logic_error&) {
        r.fail_at(value.source(), "fuel class '" + std::string(key.str()) + "' must be an integer");
      }
      TableReader hazard(*table, path, "fuel.hazard");
      L.fuel_hazard[cls] = hazard.number(value, std::string(key.str()), 0.0, 1.0);
    }
  });
  optional_table(root, path, "terrain", [&](TableReader& r, const toml::table&) {
    const toml::node& dem = r.require("dem");
    if (const auto* one = dem.as_string())
      L.dem_paths.push_back(r.resolve(one->get()));
    else if (const auto* many = dem.as_array())
      for (const auto& d : *many) {
        if (!d.as_string()) r.fail_at(d.source(), "terrain.dem must hold file names");
        L.dem_paths.push_back(r.resolve(d.as_string()->get()));
      }
    else
      r.fail_at(dem.source(), "terrain.dem must be a file name or a list of them");
    m.weights[int(RiskInput::slope)] = 0.15;
    m.weights[int(RiskInput::aspect)] = 0.10;
    m.weights[int(RiskInput::elevation)] = 0.05;
    read_weight(r, "slope_weight", m, RiskInput::slope);
    read_weight(r, "aspect_weight", m, RiskInput::aspect);
    read_weight(r, "elevation_weight", m, RiskInput::elevation);
    if (auto v = r.optional_number("slope_full_deg", 1.0, 90.0)) m.slope_deg.x1 = *v;
    if (auto v = r.optional_number("elevation_low_m", -500.0, 9000.0)) m.elevation_m.x0 = *v;
    if (auto v = r.optional_number("elevation_high_m", -500.0, 9000.0)) m.elevation_m.x1 = *v;
    if (auto v = r.optional_number("elevation_high_hazard", 0.0, 1.0)) m.elevation_m.s1 = *v;
    if (auto v = r.optional_text("hemisphere")) {
      if (*v != "north" && *v != "south")
        r.fail_at(r.require("hemisphere").source(), "terrain.hemisphere must be north or south");
      m.southern_hemisphere = *v == "south";
    }
  });
  auto distance_layer = [&](const char* name, std::optional<std::string>& file, RiskInput input,
                            maps::Ramp& ramp, double weight) {
    optional_table(root, path, name, [&](TableReader& r, const toml::table&) {
      file = r.optional_path("vector");
      if (!file) r.require("vector");
      m.weights[int(input)] = weight;
      read_weight(r, "weight", m, input);
      if (auto d = r.optional_number("distance_m", 1.0, 1e6)) ramp.x1 = *d;
    });
  };
  distance_layer("roads", L.roads, RiskInput::roads, m.road_distance_m, 0.15);
  distance_layer("settlements", L.settlements, RiskInput::settlements, m.settlement_distance_m,
                 0.10);
  optional_table(root, path, "history", [&](TableReader& r, const toml::table&) {
    L.fire_history = r.optional_path("points");
    if (!L.fire_history) r.require("points");
    m.weights[int(RiskInput::history)] = 0.10;
    read_weight(r, "weight", m, RiskInput::history);
    if (auto b = r.optional_number("bandwidth_m", 10.0, 1e5)) L.history_bandwidth_m = *b;
  });
  optional_table(root, path, "weather", [&](TableReader& r, const toml::table&) {
    if (auto a = r.optional_number("alpha", 0.0, 1.0)) c.weather.alpha = *a;
    if (auto f = r.optional_number("fwi_full", 1.0, 500.0)) c.weather.fwi_full = *f;
  });
  optional_table(root, path, "grid", [&](TableReader& r, const toml::table&) {
    if (auto res = r.optional_number("resolution_m", 5.0, 1000.0)) L.resolution_m = *res;
  });
  for (const auto& [key, node] : root) {
    static const std::set<std::string> known = {"fuel",    "terrain", "roads", "settlements",
                                                "history", "weather", "grid"};
    if (!known.count(std::string(key.str())))
      TableReader(root, path, "")
          .fail_at(node.source(), "unknown table '" + std::string(key.str()) + "'");
  }
  double total = 0;
  for (double w : m.weights)
    total += w;
  if (total <= 0)
    TableReader(root, path, "")
        .fail_at(root.source(), "the layers file names no layer with a weight");

  std::ostringstream identity;
  identity << text;
  for (const auto* f : {&L.fuel_raster, &L.roads, &L.settlements, &L.fire_history})
    if (*f) identity << describe_file(**f);
  for (const auto& d : L.dem_paths)
    identity << describe_file(d);
  const std::string id = identity.str();
  c.content_hash =
      storage::checksum_hex(reinterpret_cast<const std::uint8_t*>(id.data()), id.size());
  return c;
}

RiskLayersConfig parse_risk_layers_file(const std::string& path) {
  return parse_risk_layers_text(read_config_text(path, "layers file"), path);
}

}  // namespace vigil::host
