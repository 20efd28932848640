// DEM loading through GDAL: reprojection, mosaics, no-data, and the errors of bad input.
#include <GeographicLib/UTMUPS.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "expect_error.hpp"
#include "gdal_fixtures.hpp"
#include "test_support.hpp"
#include "vigil/maps/dem_loader.hpp"
#include "vigil/maps/preset_maps.hpp"

using namespace vigil::maps;
using vigil::test::TempDir;
using vigil::test::write_test_raster;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TerrainLoadOptions short_range(double range_m = 3000, double spacing_m = 30) {
  TerrainLoadOptions o;
  o.max_range_m = range_m;
  o.grid_spacing_m = spacing_m;
  return o;
}

Vec2 lat_lon_of(const SiteTerrain& t, int col, int row) {
  const auto& g = t.model.raw().grid;
  return t.frame.reverse(g.east_of(col), g.north_of(row));
}
}  // namespace

TEST_CASE("a UTM DEM is resampled into the local frame exactly where it is linear", "[dem]") {
  TempDir dir;
  // A plane in UTM 33N around (45 N, 15 E): bilinear resampling of a plane is exact.
  auto plane = [](double x, double y) { return 100 + 0.01 * (x - 500000) + 0.02 * (y - 4983000); };
  write_test_raster(dir.file("utm.tif"), 32633, 495000, 4988000, 25, 401, 401, plane);
  const SiteTerrain t = load_site_terrain({dir.file("utm.tif")}, 45.0, 15.0, short_range());
  const auto& raw = t.model.raw();
  int checked = 0;
  for (int r = 0; r < raw.grid.rows; r += 17)
    for (int c = 0; c < raw.grid.cols; c += 13) {
      const auto geo = lat_lon_of(t, c, r);
      int zone;
      bool north;
      double x, y;
      GeographicLib::UTMUPS::Forward(geo.x(), geo.y(), zone, north, x, y,
                                     33);  // independent of PROJ
      CHECK(raw.at(c, r) == Approx(plane(x, y)).margin(0.02));
      ++checked;
    }
  CHECK(checked > 50);
}

TEST_CASE("tiles are mosaicked in the order given, no-data is explicit", "[dem]") {
  TempDir dir;
  // Geographic tiles: west of 15 E at 100 m, east at 200 m; a third tile overlapping the west
  // one at 300 m comes last and must not win; a hole of no-data in the east tile.
  write_test_raster(dir.file("west.tif"), 4326, 14.9, 45.1, 0.0005, 201, 401,
                    [](double, double) { return 100.0; });
  write_test_raster(
      dir.file("east.tif"), 4326, 15.0, 45.1, 0.0005, 201, 401, [](double lon, double lat) {
        return (lon > 15.02 && lon < 15.025 && lat > 44.99 && lat < 45.01) ? kNaN : 200.0;
      });
  write_test_raster(dir.file("over.tif"), 4326, 14.9, 45.1, 0.0005, 201, 401,
                    [](double, double) { return 300.0; });
  const SiteTerrain t =
      load_site_terrain({dir.file("west.tif"), dir.file("east.tif"), dir.file("over.tif")}, 45.0,
                        15.0, short_range());
  const auto& raw = t.model.raw();
  int west = 0, east = 0, holes = 0;
  for (int r = 0; r < raw.grid.rows; ++r)
    for (int c = 0; c < raw.grid.cols; ++c) {
      const auto geo = lat_lon_of(t, c, r);
      const float h = raw.at(c, r);
      if (geo.y() < 14.999) {
        REQUIRE(h == 100.0f);
        ++west;
      } else if (geo.y() > 15.021 && geo.y() < 15.024 && geo.x() > 44.991 && geo.x() < 45.009) {
        REQUIRE(std::isnan(h));
        ++holes;
      } else if (geo.y() > 15.001 && (geo.y() < 15.019 || geo.y() > 15.026)) {
        REQUIRE(h == 200.0f);
        ++east;
      }
    }
  CHECK(west > 1000);
  CHECK(east > 1000);
  CHECK(holes > 10);
}

TEST_CASE("a site outside every DEM is an error naming the DEMs", "[dem]") {
  TempDir dir;
  write_test_raster(dir.file("far.tif"), 4326, 20.0, 50.0, 0.001, 50, 50,
                    [](double, double) { return 1.0; });
  CHECK_THAT(vigil::test::message_of<InputError>(
                 [&] { load_site_terrain({dir.file("far.tif")}, 45.0, 15.0, short_range()); }),
             Catch::Contains("outside every DEM") && Catch::Contains("far.tif"));
}

TEST_CASE("an unreadable DEM is an error naming the file", "[dem]") {
  TempDir dir;
  std::ofstream(dir.file("junk.tif")) << "this is not a raster";
  CHECK_THAT(vigil::test::message_of<InputError>(
                 [&] { load_site_terrain({dir.file("junk.tif")}, 45.0, 15.0, short_range()); }),
             Catch::Contains("junk.tif") && Catch::Contains("cannot read"));
  CHECK_THROWS_AS(load_site_terrain({dir.file("missing.tif")}, 45.0, 15.0, short_range()),
                  InputError);
}

TEST_CASE("a DEM covering part of the view leaves the rest beyond, and the summary counts it",
          "[dem]") {
  TempDir dir;
  // The DEM stops 1.6 km east of the mast, 3.9 km west of it.
  write_test_raster(dir.file("half.tif"), 4326, 14.95, 45.05, 0.0002, 351, 501,
                    [](double, double) { return 0.0; });
  const SiteTerrain t = load_site_terrain({dir.file("half.tif")}, 45.0, 15.0, short_range());
  const Camera east(Intrinsics{200, 100, 200, 200, 100, 50, {}}, {90.0, -5.0, 0.0},
                    Vec3(0, 0, 200));
  const Camera west(Intrinsics{200, 100, 200, 200, 100, 50, {}}, {270.0, -5.0, 0.0},
                    Vec3(0, 0, 200));
  CastOptions o;
  o.max_range_m = 3000;
  const MapSummary se = summarize(build_preset_maps(east, t, o));
  const MapSummary sw = summarize(build_preset_maps(west, t, o));
  // Rays that would meet the plane between 1.6 km (where the DEM stops) and 3 km (the range)
  // are terrain looking west and beyond looking east.
  CHECK(se.beyond > sw.beyond + 1500);
  CHECK(se.terrain + 1500 < sw.terrain);
  CHECK(se.terrain > 2000);
  CHECK(se.beyond + se.terrain + se.sky + se.water == se.pixels);
}

TEST_CASE("a water raster marks ground points as water", "[dem]") {
  TempDir dir;
  write_test_raster(dir.file("dem.tif"), 4326, 14.95, 45.05, 0.0005, 201, 201,
                    [](double, double) { return 0.0; });
  write_test_raster(dir.file("water.tif"), 4326, 14.95, 45.05, 0.0005, 201, 201,
                    [](double, double lat) { return lat > 45.005 ? 1.0 : 0.0; });
  TerrainLoadOptions o = short_range();
  o.water_raster = dir.file("water.tif");
  const SiteTerrain t = load_site_terrain({dir.file("dem.tif")}, 45.0, 15.0, o);
  const Camera north(Intrinsics{100, 100, 100, 100, 50, 50, {}}, {0.0, -10.0, 0.0},
                     Vec3(0, 0, 100));
  CastOptions cast;
  cast.max_range_m = 3000;
  const PresetMaps m = build_preset_maps(north, t, cast);
  int water = 0, land = 0;
  for (std::size_t i = 0; i < m.pixel_class.size(); ++i) {
    if (m.pixel_class[i] == PixelClass::water) {
      CHECK(m.lat_deg[i] > 45.0045);  // within a raster cell of the shore
      ++water;
    } else if (m.pixel_class[i] == PixelClass::terrain) {
      CHECK(m.lat_deg[i] < 45.0055);
      ++land;
    }
  }
  CHECK(water > 100);
  CHECK(land > 100);
}

TEST_CASE("a Web-Mercator (EPSG:3857) DEM is accepted as input and measured in metres", "[dem]") {
  TempDir dir;
  constexpr double kR = 6378137.0;
  // Heights as a function of geodetic position; the raster's posts are Mercator coordinates.
  auto height_at = [](double lat, double lon) {
    return 100 + 2000 * (lat - 45) + 1000 * (lon - 15);
  };
  auto from_mercator = [&](double x, double y) {
    const double lon = x / kR * 180 / M_PI, lat = std::atan(std::sinh(y / kR)) * 180 / M_PI;
    return height_at(lat, lon);
  };
  const double x0 = 15.0 * M_PI / 180 * kR - 6000,
               y0 = kR * std::log(std::tan(M_PI / 4 + 45.0 * M_PI / 360)) + 6000;
  write_test_raster(dir.file("merc.tif"), 3857, x0, y0, 20, 601, 601, from_mercator);
  const SiteTerrain t =
      load_site_terrain({dir.file("merc.tif")}, 45.0, 15.0, short_range(3000, 30));
  const auto& raw = t.model.raw();
  for (int r = 0; r < raw.grid.rows; r += 11)
    for (int c = 0; c < raw.grid.cols; c += 11) {
      const auto geo = lat_lon_of(t, c, r);
      REQUIRE(raw.at(c, r) == Approx(height_at(geo.x(), geo.y())).margin(0.05));
    }
  // The grid is metric: 3 km of range needs ~3 km / 30 m posts each way, not the 1.41x more
  // that Mercator "metres" at 45 N would suggest.
  CHECK(raw.grid.cols == 2 * (100 + 1) + 1);
}
