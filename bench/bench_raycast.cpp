// Benchmark of issue #2: one preset on N47E009 from a mast on the Pfänder looking west across
// Lake Constance, 40 km range, at 1200x676 and 1920x1080; the hierarchical caster against the
// dense reference in the same run; peak RSS; stored size and decode time of the preset's layers.
//
//   build/bench/bench_raycast [path/to/N47E009.hgt]
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "vigil/maps/dem_loader.hpp"
#include "vigil/maps/preset_maps.hpp"
#include "vigil/storage/map_store.hpp"
#include "vigil/storage/preset_layers.hpp"

using namespace vigil;
using bench::best_of;
using bench::Clock;
using bench::seconds_since;

namespace {

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto dem_path = bench::benchmark_dem(argc, argv);
  if (!dem_path) return 0;
  const std::string& dem = *dem_path;
  constexpr double lat = 47.5065, lon = 9.7802, camera_z = 1060.0 + 12.0;
  maps::TerrainLoadOptions load;
  load.max_range_m = 40000;
  const auto t_load = Clock::now();
  const maps::SiteTerrain terrain = maps::load_site_terrain({dem}, lat, lon, load);
  const double load_s = seconds_since(t_load);
  const auto& g = terrain.model.raw().grid;
  std::printf("terrain: %d x %d posts at %.1f m, loaded and resampled in %.3f s (once per site)\n",
              g.cols, g.rows, g.spacing_m, load_s);
  std::printf("threads: %d (OMP_NUM_THREADS or all cores)\n\n", int(sysconf(_SC_NPROCESSORS_ONLN)));
  std::printf(
      "| image | hierarchical s | dense reference s | speed-up | stored MB | decode ms (warm) "
      "| decode ms (cold) | terrain %% |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");

  struct Resolution {
    int w, h;
    double f;
  };
  // Same field of view at both sizes: the paper's camera and its full-HD equivalent.
  for (const Resolution r :
       {Resolution{1200, 676, 1423.0}, Resolution{1920, 1080, 1423.0 * 1920 / 1200}}) {
    const maps::Camera camera({r.w, r.h, r.f, r.f, r.w / 2.0, r.h / 2.0, {}}, {250.0, -2.0, 0.0},
                              maps::Vec3(0, 0, camera_z));
    maps::PresetMaps fast;
    const double fast_s =
        best_of(3, [&] { fast = maps::build_preset_maps(camera, terrain, maps::CastOptions{}); });
    maps::CastOptions dense_options;
    dense_options.traversal = maps::Traversal::dense;
    const double dense_s =
        best_of(1, [&] { maps::build_preset_maps(camera, terrain, dense_options); });

    const std::string db = (std::filesystem::temp_directory_path() /
                            ("vigil-bench-" + std::to_string(getpid()) + ".db"))
                               .string();
    std::filesystem::remove(db);
    std::size_t stored = 0;
    double decode_ms = 0, cold_decode_ms = 0;
    {
      auto store = storage::MapStore::open(db);
      storage::WriteOptions write;
      write.created_at_utc = "2026-01-01T00:00:00Z";
      store.write_layer_set({"pfaender", lat, lon, 1060, 12, 0.13, 40000},
                            {"cam", "pfaender", r.w, r.h, r.f, r.f, r.w / 2.0, r.h / 2.0, {}},
                            {"cam", "p01", 250, -2, 0, r.f, r.f, "bench"}, storage::kGeometryKind,
                            storage::geometry_layers(fast), write);
      stored = store.latest_set("cam", "p01", storage::kGeometryKind)->stored_bytes;
      // Cold: fresh buffers, page faults included. Warm: a map cache decoding into the buffers
      // it holds (read, checksum, decompress, dequantise), as a mast switching presets does.
      cold_decode_ms = 1000 * best_of(1, [&] {
                         const auto m = storage::preset_maps_from_layers(
                             store.read_layers("cam", "p01", storage::kGeometryKind));
                         if (m.width_px != r.w) std::abort();
                       });
      std::vector<storage::Layer> cache;
      decode_ms = 1000 * best_of(5, [&] {
                    store.read_layers_into("cam", "p01", storage::kGeometryKind, {}, cache);
                    if (cache.size() != 6) std::abort();
                  });
    }
    for (const char* suffix : {"", "-wal", "-shm"})
      std::filesystem::remove(db + suffix);
    const auto s = maps::summarize(fast);
    std::printf("| %dx%d | %.3f | %.2f | %.1fx | %.2f | %.1f | %.1f | %.1f |\n", r.w, r.h, fast_s,
                dense_s, dense_s / fast_s, double(stored) / 1e6, decode_ms, cold_decode_ms,
                100.0 * double(s.terrain + s.water) / double(s.pixels));
  }
  std::printf("\npeak RSS: %.0f MB\n", peak_rss_mb());
  return 0;
}
