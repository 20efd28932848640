#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "clock.hpp"
#include "progress_bar.hpp"
#include "site_setup.hpp"
#include "vigil/host/commands.hpp"
#include "vigil/host/site_file.hpp"
#include "vigil/maps/dem_loader.hpp"
#include "vigil/maps/preset_maps.hpp"
#include "vigil/storage/map_store.hpp"
#include "vigil/storage/preset_layers.hpp"

namespace vigil::host {
namespace {

// Everything that determines a preset's geometry layers, hashed: same hash, same maps.
std::string calibration_hash(const SiteConfig& site, double ground_m, const maps::Intrinsics& k,
                             const PresetConfig& p, const std::string& dem_source,
                             const std::optional<std::string>& water) {
  std::ostringstream s;
  s << std::setprecision(17) << site.lat_deg << ' ' << site.lon_deg << ' ' << ground_m << ' '
    << site.mast_height_m << ' ' << site.refraction_k << ' ' << site.max_range_m << ' '
    << site.grid_spacing_m << ' ' << k.width_px << ' ' << k.height_px << ' ' << k.fx_px << ' '
    << k.fy_px << ' ' << k.cx_px << ' ' << k.cy_px << ' ' << k.distortion.k1 << ' '
    << k.distortion.k2 << ' ' << k.distortion.p1 << ' ' << k.distortion.p2 << ' ' << k.distortion.k3
    << ' ' << p.orientation.pan_deg << ' ' << p.orientation.tilt_deg << ' '
    << p.orientation.roll_deg << ' ' << dem_source << ' ' << water.value_or("");
  const std::string text = s.str();
  return storage::checksum_hex(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

std::string percent(std::size_t part, std::size_t whole) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << (whole ? 100.0 * double(part) / double(whole) : 0.0)
    << " %";
  return s.str();
}

void print_summary(std::ostream& out, const std::string& name, const maps::MapSummary& s,
                   double seconds, std::size_t stored_bytes) {
  out << std::fixed << std::setprecision(0);
  out << name << ": terrain " << percent(s.terrain, s.pixels) << ", water "
      << percent(s.water, s.pixels) << ", sky " << percent(s.sky, s.pixels) << ", beyond "
      << percent(s.beyond, s.pixels) << "\n";
  if (s.terrain + s.water > 0) {
    out << "  distance min/median/max " << s.distance_min_m << " / " << s.distance_median_m << " / "
        << s.distance_max_m << " m; coverage " << std::setprecision(3) << std::defaultfloat
        << s.coverage_min_m2 << " .. " << s.coverage_max_m2 << " m2/px\n";
  }
  out << std::fixed << std::setprecision(2) << "  ray cast " << seconds << " s, stored "
      << std::setprecision(2) << double(stored_bytes) / 1e6 << " MB\n";
}

}  // namespace

int maps_build(const MapsBuildArgs& args, std::ostream& out) {
  const SiteConfig site = parse_site_file(args.site_path);
  if (args.preset_id) {
    bool found = false;
    for (const auto& c : site.cameras)
      for (const auto& p : c.presets)
        found = found || p.id == *args.preset_id;
    if (!found)
      throw ConfigError(args.site_path + ": no preset '" + *args.preset_id + "' in the site file");
  }
  const auto water = args.water_path ? args.water_path : site.water_raster;
  const LoadedSite loaded = load_site(site, args.dem_paths, args.water_path);
  const maps::SiteTerrain& terrain = loaded.terrain;
  const double ground_m = loaded.ground_m, camera_z = loaded.camera_z_m, load_s = loaded.load_s;
  const auto& g = terrain.model.raw().grid;
  out << "site " << site.id << ": terrain " << g.cols << " x " << g.rows << " posts at "
      << std::fixed << std::setprecision(1) << g.spacing_m << " m from " << terrain.dem_source
      << " (" << std::setprecision(2) << load_s << " s); camera at " << std::setprecision(1)
      << camera_z << " m\n";

  auto store = storage::MapStore::open(args.db_path);
  const storage::SiteRecord site_record{site.id,         site.lat_deg,       site.lon_deg,
                                        ground_m,        site.mast_height_m, site.refraction_k,
                                        site.max_range_m};
  for (const auto& cam : site.cameras) {
    for (const auto& preset : cam.presets) {
      if (args.preset_id && preset.id != *args.preset_id) continue;
      const maps::Intrinsics k = cam.intrinsics_for(preset);
      const maps::Camera camera(k, preset.orientation, maps::Vec3(0.0, 0.0, camera_z));
      const std::string name = cam.id + "/" + preset.id;
      maps::CastOptions cast;
      cast.max_range_m = site.max_range_m;
      cast.traversal =
          args.dense_reference ? maps::Traversal::dense : maps::Traversal::hierarchical;
      ProgressBar bar("ray casting " + name, args.progress);
      cast.progress = [&bar](int done, int total) { bar.update(done, total); };
      const auto c0 = std::chrono::steady_clock::now();
      const maps::PresetMaps maps = maps::build_preset_maps(camera, terrain, cast);
      const double cast_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();

      const storage::CameraRecord camera_record{
          cam.id,
          site.id,
          cam.intrinsics.width_px,
          cam.intrinsics.height_px,
          cam.intrinsics.fx_px,
          cam.intrinsics.fy_px,
          cam.intrinsics.cx_px,
          cam.intrinsics.cy_px,
          {k.distortion.k1, k.distortion.k2, k.distortion.p1, k.distortion.p2, k.distortion.k3}};
      const storage::PresetRecord preset_record{
          cam.id,
          preset.id,
          preset.orientation.pan_deg,
          preset.orientation.tilt_deg,
          preset.orientation.roll_deg,
          k.fx_px,
          k.fy_px,
          calibration_hash(site, ground_m, k, preset, terrain.dem_source, water)};
      storage::WriteOptions write;
      write.created_at_utc = utc_now_iso8601();
      write.dem_source = terrain.dem_source;
      store.write_layer_set(site_record, camera_record, preset_record, storage::kGeometryKind,
                            storage::geometry_layers(maps), write);
      const auto stored = store.latest_set(cam.id, preset.id, storage::kGeometryKind);
      print_summary(out, name, maps::summarize(maps), cast_s, stored ? stored->stored_bytes : 0);
    }
  }
  return 0;
}

}  // namespace vigil::host
