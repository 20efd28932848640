#include "vigil/eval/scene_maps.hpp"

#include "vigil/storage/map_store.hpp"
#include "vigil/storage/preset_layers.hpp"

namespace vigil::eval {
namespace {

template <typename T, typename M>
void fill(M& out, const std::vector<T>& values, int w, int h) {
  out.create(h, w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      out(v, u) = values[std::size_t(v) * std::size_t(w) + std::size_t(u)];
}

}  // namespace

detect::SceneMaps load_scene_maps(const std::filesystem::path& db_path, const std::string& camera,
                                  const std::string& preset) {
  auto store = storage::MapStore::open_read_only(db_path.string());
  const maps::PresetMaps m =
      storage::preset_maps_from_layers(store.read_layers(camera, preset, storage::kGeometryKind));
  const int w = m.width_px, h = m.height_px;
  detect::SceneMaps out;
  out.pixel_class.create(h, w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      out.pixel_class(v, u) = std::uint8_t(m.pixel_class[m.index(u, v)]);
  fill(out.distance_m, m.distance_m, w, h);
  fill(out.coverage_m2, m.coverage_m2, w, h);
  fill(out.lat_deg, m.lat_deg, w, h);
  fill(out.lon_deg, m.lon_deg, w, h);
  if (const auto record = store.preset(camera, preset)) out.focal_length_px = record->fx_px;
  if (store.latest_set(camera, preset, storage::kFireRiskKind))
    fill(out.fri,
         storage::fire_risk_from_layers(store.read_layers(camera, preset, storage::kFireRiskKind),
                                        w, h),
         w, h);
  return out;
}

}  // namespace vigil::eval
