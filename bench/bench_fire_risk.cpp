// Benchmark of issue #3: the twice-a-day FRI refresh of 1920x1080 presets on one core, by
// resampling the static index through the stored ground points, against ray casting the preset
// again (what a refresh without stored ground points would cost) in the same run.
//
//   build/bench/bench_fire_risk [path/to/N47E009.hgt]
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bench_support.hpp"
#include "vigil/host/fire_risk_refresh.hpp"
#include "vigil/maps/dem_loader.hpp"
#include "vigil/maps/preset_maps.hpp"
#include "vigil/storage/preset_layers.hpp"

using namespace vigil;
using bench::best_of;

int main(int argc, char** argv) {
  const auto dem_path = bench::benchmark_dem(argc, argv);
  if (!dem_path) return 0;
  const std::string& dem = *dem_path;
  omp_set_num_threads(1);  // the target is for one core
  constexpr double lat = 47.5065, lon = 9.7802;
  maps::TerrainLoadOptions load;
  load.max_range_m = 40000;
  const auto terrain = maps::load_site_terrain({dem}, lat, lon, load);
  const maps::Camera camera({1920, 1080, 2277, 2277, 960, 540, {}}, {250, -2, 0},
                            maps::Vec3(0, 0, 1072));
  maps::PresetMaps geometry;
  const double cast_s =
      best_of(1, [&] { geometry = maps::build_preset_maps(camera, terrain, maps::CastOptions{}); });

  // A static index at 60 m over the range, varying smoothly like a real one.
  maps::GeoRaster index;
  index.cols = index.rows = 1337;
  index.dlat_deg = 60.0 / 111320;
  index.dlon_deg = 60.0 / (111320 * std::cos(lat * M_PI / 180));
  index.lat0_deg = lat + 668 * index.dlat_deg;
  index.lon0_deg = lon - 668 * index.dlon_deg;
  index.values.resize(std::size_t(index.cols) * index.rows);
  index.flags.assign(index.values.size(), 0);
  for (std::size_t k = 0; k < index.values.size(); ++k)
    index.values[k] =
        float(0.5 + 0.4 * std::sin(double(k % 1337) / 37.0) * std::cos(double(k / 1337) / 53.0));

  maps::FriSampling sampled;
  const double sample_s =
      best_of(5, [&] { sampled = maps::sample_fire_risk(geometry, index, 0.8, 0.5f); });

  const std::string db = (std::filesystem::temp_directory_path() /
                          ("vigil-bench-fri-" + std::to_string(getpid()) + ".db"))
                             .string();
  constexpr int kPresets = 64;
  double one_s = 0, all_s = 0;
  {
    auto store = storage::MapStore::open(db);
    storage::WriteOptions write;
    write.created_at_utc = "2026-01-01T00:00:00Z";
    const auto layers = storage::geometry_layers(geometry);
    std::vector<storage::PresetRecord> presets;
    for (int p = 0; p < kPresets; ++p) {
      std::string id = "p";  // (not "p" + to_string: GCC 12's false -Wrestrict, bug 105651)
      id += std::to_string(p);
      presets.push_back({"cam", id, 250, -2, 0, 2277, 2277, "bench"});
      store.write_layer_set({"pfaender", lat, lon, 1060, 12, 0.13, 40000},
                            {"cam", "pfaender", 1920, 1080, 2277, 2277, 960, 540, {}},
                            presets.back(), storage::kGeometryKind, layers, write);
    }
    one_s = best_of(3, [&] {
      host::refresh_preset_fri(store, presets[0], index, 0.8, 0.5f, "{}", write.created_at_utc,
                               "bench");
    });
    all_s = best_of(1, [&] {
      for (const auto& p : presets)
        host::refresh_preset_fri(store, p, index, 0.8, 0.5f, "{}", write.created_at_utc, "bench");
    });
  }
  for (const char* suffix : {"", "-wal", "-shm"})
    std::filesystem::remove(db + suffix);

  std::printf(
      "one core, 1920x1080 preset of the Pfaender on N47E009, static index 1337 x 1337 cells at 60 "
      "m\n\n");
  std::printf("| step | seconds | vs ray casting again |\n|---|---|---|\n");
  std::printf("| ray cast the preset (the alternative) | %.3f | 1.0x |\n", cast_s);
  std::printf("| resample the static index through the ground points | %.4f | %.0fx faster |\n",
              sample_s, cast_s / sample_s);
  std::printf(
      "| refresh one preset (read ground points, resample, store the FRI layer) | %.4f | %.0fx "
      "faster |\n",
      one_s, cast_s / one_s);
  std::printf("| refresh %d presets in one call | %.2f (%.4f per preset) | |\n", kPresets, all_s,
              all_s / kPresets);
  return 0;
}
