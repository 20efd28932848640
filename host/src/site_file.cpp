#include "vigil/host/site_file.hpp"

#include <toml++/toml.h>

#include "toml_reader.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace vigil::host {
namespace {

const toml::table& require_table(const toml::table& parent, const std::string& key,
                                 const std::string& path, const std::string& parent_name) {
  const toml::node* node = parent.get(key);
  if (!node) {
    std::ostringstream s;
    s << path << ":" << parent.source().begin.line << ":" << parent.source().begin.column << ": "
      << (parent_name.empty() ? "the file" : "[" + parent_name + "]") << " has no [" << key
      << "] table";
    throw ConfigError(s.str());
  }
  const auto* table = node->as_table();
  if (!table)
    TableReader(parent, path, parent_name).fail_at(node->source(), "'" + key + "' must be a table");
  return *table;
}

const toml::array& require_array_of_tables(TableReader& reader, const std::string& key) {
  const toml::node& node = reader.require(key);
  const auto* array = node.as_array();
  if (!array || !array->is_array_of_tables() || array->empty())
    reader.fail_at(node.source(),
                   reader.field(key) + " must be one or more [[" + key + "]] tables");
  return *array;
}

PresetConfig parse_preset(const toml::table& t, const std::string& path, const std::string& name) {
  TableReader r(t, path, name);
  PresetConfig p;
  p.id = r.text("id");
  p.orientation.pan_deg = r.number("pan_deg", -360.0, 360.0);
  p.orientation.tilt_deg = r.number("tilt_deg", -90.0, 90.0);
  p.orientation.roll_deg = r.optional_number("roll_deg", -180.0, 180.0).value_or(0.0);
  p.fx_px = r.optional_number("fx_px", 1.0, 1e6);
  p.fy_px = r.optional_number("fy_px", 1.0, 1e6);
  r.reject_unknown_keys();
  return p;
}

CameraConfig parse_camera(const toml::table& t, const std::string& path, const std::string& name) {
  TableReader r(t, path, name);
  CameraConfig c;
  c.id = r.text("id");
  auto& k = c.intrinsics;
  k.width_px = r.positive_int("width_px", 20000);
  k.height_px = r.positive_int("height_px", 20000);
  k.fx_px = r.number("fx_px", 1.0, 1e6);
  k.fy_px = r.number("fy_px", 1.0, 1e6);
  k.cx_px = r.number("cx_px", -k.width_px, 2.0 * k.width_px);
  k.cy_px = r.number("cy_px", -k.height_px, 2.0 * k.height_px);
  if (const toml::node* node = r.find("distortion")) {
    const auto* array = node->as_array();
    if (!array || array->size() != 5)
      r.fail_at(node->source(), r.field("distortion") + " must be [k1, k2, p1, p2, k3]");
    double* coefficients[5] = {&k.distortion.k1, &k.distortion.k2, &k.distortion.p1,
                               &k.distortion.p2, &k.distortion.k3};
    for (std::size_t i = 0; i < 5; ++i)
      *coefficients[i] =
          r.number(*array->get(i), "distortion[" + std::to_string(i) + "]", -100.0, 100.0);
  }
  const toml::array& presets = require_array_of_tables(r, "presets");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < presets.size(); ++i) {
    const toml::table& pt = *presets.get(i)->as_table();
    c.presets.push_back(parse_preset(pt, path, name + ".presets[" + std::to_string(i) + "]"));
    if (!ids.insert(c.presets.back().id).second)
      TableReader(pt, path, name)
          .fail_at(pt.source(), "preset id '" + c.presets.back().id + "' appears twice");
  }
  r.reject_unknown_keys();
  return c;
}

}  // namespace

maps::Intrinsics CameraConfig::intrinsics_for(const PresetConfig& preset) const {
  maps::Intrinsics k = intrinsics;
  if (preset.fx_px) k.fx_px = *preset.fx_px;
  if (preset.fy_px) k.fy_px = *preset.fy_px;
  return k;
}

SiteConfig parse_site_text(const std::string& text, const std::string& path) {
  const toml::table root = parse_toml(text, path);
  SiteConfig site;
  site.path = path;
  {
    TableReader r(require_table(root, "site", path, ""), path, "site");
    site.id = r.text("id");
    site.lat_deg = r.number("lat_deg", -90.0, 90.0);
    site.lon_deg = r.number("lon_deg", -180.0, 180.0);
    site.ground_elevation_m = r.optional_number("ground_elevation_m", -500.0, 9000.0);
    site.mast_height_m = r.number("mast_height_m", 0.0, 1000.0);
    r.reject_unknown_keys();
  }
  if (root.get("terrain")) {
    TableReader r(require_table(root, "terrain", path, ""), path, "terrain");
    site.refraction_k = r.optional_number("refraction_k", -1.0, 1.0).value_or(site.refraction_k);
    site.max_range_m = r.optional_number("max_range_m", 100.0, 200000.0).value_or(site.max_range_m);
    site.grid_spacing_m = r.optional_number("grid_spacing_m", 1.0, 1000.0).value_or(0.0);
    site.water_raster = r.optional_path("water_raster");
    r.reject_unknown_keys();
  }
  TableReader top(root, path, "");
  const toml::node* cameras_node = root.get("cameras");
  const auto* cameras = cameras_node ? cameras_node->as_array() : nullptr;
  if (!cameras || !cameras->is_array_of_tables() || cameras->empty())
    top.fail_at(cameras_node ? cameras_node->source() : root.source(),
                "the file needs one or more [[cameras]]");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < cameras->size(); ++i) {
    const toml::table& ct = *cameras->get(i)->as_table();
    site.cameras.push_back(parse_camera(ct, path, "cameras[" + std::to_string(i) + "]"));
    if (!ids.insert(site.cameras.back().id).second)
      top.fail_at(ct.source(), "camera id '" + site.cameras.back().id + "' appears twice");
  }
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (k != "site" && k != "terrain" && k != "cameras")
      top.fail_at(node.source(), "unknown table '" + k + "'");
  }
  return site;
}

SiteConfig parse_site_file(const std::string& path) {
  return parse_site_text(read_config_text(path, "site file"), path);
}

}  // namespace vigil::host
