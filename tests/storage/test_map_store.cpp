// The map store on real SQLite files: versions, snapshots, checksums, a writer killed mid-set.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "test_support.hpp"
#include "vigil/storage/map_store.hpp"
#include "vigil/storage/preset_layers.hpp"

using namespace vigil::storage;
using vigil::maps::PixelClass;

namespace {

vigil::maps::PresetMaps sample_maps(int w, int h, float distance_scale) {
  vigil::maps::PresetMaps m;
  m.width_px = w;
  m.height_px = h;
  const std::size_t n = std::size_t(w) * h;
  m.pixel_class.resize(n);
  m.lat_deg.resize(n);
  m.lon_deg.resize(n);
  m.elevation_m.resize(n);
  m.distance_m.resize(n);
  m.coverage_m2.resize(n);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = m.index(u, v);
      const bool sky = v < h / 3;
      m.pixel_class[i] =
          sky ? PixelClass::sky : (u < w / 4 ? PixelClass::water : PixelClass::terrain);
      const double nan = std::nan("");
      m.lat_deg[i] = sky ? nan : 47.5 - 0.0001 * v;
      m.lon_deg[i] = sky ? nan : 9.7 + 0.0001 * u;
      m.elevation_m[i] = sky ? float(nan) : float(400 + 0.37 * u);
      m.distance_m[i] = sky ? float(nan) : float(distance_scale * (1 + 1000.0 / (v + 1)));
      m.coverage_m2[i] =
          sky ? float(nan) : float(m.distance_m[i] * m.distance_m[i] / (1423.0 * 1423.0));
    }
  return m;
}

const SiteRecord kSite{"pfaender", 47.5065, 9.7802, 1060, 12, 0.13, 40000};
const CameraRecord kCamera{"cam0", "pfaender", 64, 48, 1423, 1423, 32, 24, {}};
const PresetRecord kPreset{"cam0", "p01", 250, -2, 0, 1423, 1423, "hash-1"};

WriteOptions options() {
  WriteOptions o;
  o.created_at_utc = "2026-12-13T12:00:00Z";
  o.dem_source = "N47E009.hgt";
  return o;
}

}  // namespace

TEST_CASE("a preset's layers round-trip through a SQLite file", "[map_store]") {
  vigil::test::TempDir dir;
  const auto maps = sample_maps(64, 48, 1.0f);
  {
    auto store = MapStore::open(dir.file("maps.db"));
    CHECK(store.write_layer_set(kSite, kCamera, kPreset, kGeometryKind, geometry_layers(maps),
                                options()) == 1);
  }
  auto store = MapStore::open_read_only(dir.file("maps.db"));
  CHECK(store.schema_version() == kSchemaVersion);
  const auto back = preset_maps_from_layers(store.read_layers("cam0", "p01", kGeometryKind));
  REQUIRE(back.pixel_class == maps.pixel_class);
  for (std::size_t i = 0; i < maps.pixel_class.size(); ++i) {
    if (maps.pixel_class[i] == PixelClass::sky) {
      REQUIRE(std::isnan(back.distance_m[i]));
      REQUIRE(std::isnan(back.lat_deg[i]));
      continue;
    }
    REQUIRE(std::abs(back.lat_deg[i] - maps.lat_deg[i]) <= kLatLonStepDeg / 2 + 1e-12);
    REQUIRE(std::abs(back.lon_deg[i] - maps.lon_deg[i]) <= kLatLonStepDeg / 2 + 1e-12);
    REQUIRE(std::abs(back.elevation_m[i] - maps.elevation_m[i]) <= kElevationStepM / 2 + 1e-4);
    REQUIRE(std::abs(back.distance_m[i] / maps.distance_m[i] - 1) <= kDistanceLogStep / 2 + 1e-7);
    REQUIRE(std::abs(back.coverage_m2[i] / maps.coverage_m2[i] - 1) <= kCoverageLogStep / 2 + 1e-7);
  }
  const auto info = store.latest_set("cam0", "p01", kGeometryKind);
  REQUIRE(info.has_value());
  CHECK(info->version == 1);
  CHECK(info->dem_source == "N47E009.hgt");
  CHECK(info->calibration_hash == "hash-1");
  CHECK(store.preset("cam0", "p01")->pan_deg == 250);
  CHECK(store.camera("cam0")->site_id == "pfaender");
  CHECK(store.site("pfaender")->mast_height_m == 12);
}

TEST_CASE("new versions replace old ones, old ones are pruned", "[map_store]") {
  vigil::test::TempDir dir;
  auto store = MapStore::open(dir.file("maps.db"));
  WriteOptions o = options();
  o.keep_versions = 2;
  for (int k = 1; k <= 4; ++k)
    CHECK(store.write_layer_set(kSite, kCamera, kPreset, kGeometryKind,
                                geometry_layers(sample_maps(64, 48, float(k))), o) == k);
  const auto back = preset_maps_from_layers(store.read_layers("cam0", "p01", kGeometryKind));
  CHECK(back.distance_m[store.latest_set("cam0", "p01", kGeometryKind)->width_px * 40] ==
        Approx(sample_maps(64, 48, 4.0f).distance_m[64 * 40]).epsilon(1e-4));
  auto count = store.database().prepare("SELECT COUNT(*) FROM layer_sets");
  count.step();
  CHECK(count.column_int(0) == 2);
}

TEST_CASE("a tampered layer is rejected whole with its name", "[map_store]") {
  vigil::test::TempDir dir;
  auto store = MapStore::open(dir.file("maps.db"));
  store.write_layer_set(kSite, kCamera, kPreset, kGeometryKind,
                        geometry_layers(sample_maps(64, 48, 1)), options());
  store.database().exec(
      "UPDATE layers SET data = CAST(zeroblob(100) AS BLOB) WHERE name = 'distance'");
  CHECK_THROWS_WITH(store.read_layers("cam0", "p01", kGeometryKind),
                    Catch::Contains("'distance'") && Catch::Contains("corrupt"));
  CHECK_THROWS_WITH(store.read_layers("cam0", "p02", kGeometryKind),
                    Catch::Contains("no geometry layers"));
}

TEST_CASE("a writer killed in the middle of a set leaves the previous version readable",
          "[map_store]") {
  vigil::test::TempDir dir;
  const std::string path = dir.file("maps.db");
  const auto v1 = sample_maps(64, 48, 1.0f);
  {
    auto store = MapStore::open(path);
    store.write_layer_set(kSite, kCamera, kPreset, kGeometryKind, geometry_layers(v1), options());
  }
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    auto store = MapStore::open(path);
    WriteOptions o = options();
    int written = 0;
    o.after_layer_written = [&](const std::string&) {
      if (++written == 3) raise(SIGKILL);  // mid-transaction, no cleanup of any kind
    };
    store.write_layer_set(kSite, kCamera, kPreset, kGeometryKind,
                          geometry_layers(sample_maps(64, 48, 9.0f)), o);
    _exit(0);  // not reached
  }
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);

  auto store = MapStore::open(path);
  const auto info = store.latest_set("cam0", "p01", kGeometryKind);
  REQUIRE(info.has_value());
  CHECK(info->version == 1);
  const auto back = preset_maps_from_layers(store.read_layers("cam0", "p01", kGeometryKind));
  CHECK(back.pixel_class == v1.pixel_class);
  CHECK(back.distance_m[64 * 40] == Approx(v1.distance_m[64 * 40]).epsilon(1e-4));
  // And the store still takes new versions.
  CHECK(store.write_layer_set(kSite, kCamera, kPreset, kGeometryKind, geometry_layers(v1),
                              options()) == 2);
}

TEST_CASE("a store from a newer schema is refused", "[map_store]") {
  vigil::test::TempDir dir;
  { MapStore::open(dir.file("maps.db")).database().exec("PRAGMA user_version = 99"); }
  CHECK_THROWS_WITH(MapStore::open(dir.file("maps.db")), Catch::Contains("newer"));
  CHECK_THROWS_WITH(MapStore::open_read_only(dir.file("maps.db")), Catch::Contains("newer"));
}

TEST_CASE("a file that is not a map store is refused", "[map_store]") {
  vigil::test::TempDir dir;
  { Database(dir.file("other.db"), Database::Mode::read_write_create).exec("CREATE TABLE t (x)"); }
  CHECK_THROWS_WITH(MapStore::open_read_only(dir.file("other.db")),
                    Catch::Contains("not a Vigil map store"));
}

TEST_CASE("reading into a map cache reuses its buffers, a corrupt set leaves it empty",
          "[map_store]") {
  vigil::test::TempDir dir;
  auto store = MapStore::open(dir.file("maps.db"));
  store.write_layer_set(kSite, kCamera, kPreset, kGeometryKind,
                        geometry_layers(sample_maps(64, 48, 1)), options());
  std::vector<Layer> cache;
  store.read_layers_into("cam0", "p01", kGeometryKind, {}, cache);
  REQUIRE(cache.size() == 6);
  const auto* distance =
      std::get<std::vector<float>>(std::find_if(cache.begin(), cache.end(),
                                                [](const Layer& l) { return l.name == "distance"; })
                                       ->values)
          .data();
  store.read_layers_into("cam0", "p01", kGeometryKind, {}, cache);
  const auto& again = *std::find_if(cache.begin(), cache.end(),
                                    [](const Layer& l) { return l.name == "distance"; });
  CHECK(std::get<std::vector<float>>(again.values).data() ==
        distance);  // same memory, decoded again
  CHECK(std::get<std::vector<float>>(again.values)[64 * 40] ==
        Approx(sample_maps(64, 48, 1).distance_m[64 * 40]).epsilon(1e-4));

  store.database().exec("UPDATE layers SET checksum = 'x' WHERE name = 'lat'");
  CHECK_THROWS_AS(store.read_layers_into("cam0", "p01", kGeometryKind, {}, cache), StorageError);
  CHECK(cache.empty());
  CHECK_THROWS_WITH(store.read_layers("cam0", "p01", kGeometryKind, {"nope"}),
                    Catch::Contains("'nope' not stored"));
}
