// The static fire risk index from tiny GIS layers held in GDAL's in-memory file system.
#include <cpl_vsi.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "gdal_fixtures.hpp"
#include "vigil/maps/dem_loader.hpp"
#include "vigil/maps/fire_risk_layers.hpp"

using namespace vigil::maps;

namespace {

void write_memory_file(const std::string& path, const std::string& text) {
  VSILFILE* f = VSIFOpenL(path.c_str(), "wb");
  REQUIRE(f);
  VSIFWriteL(text.data(), 1, text.size(), f);
  VSIFCloseL(f);
}

FireRiskLayers fuel_only(const std::string& raster) {
  FireRiskLayers l;
  l.fuel_raster = raster;
  l.fuel_hazard = {{1, 0.8}, {2, 0.2}};
  l.resolution_m = 30;
  for (auto& w : l.model.weights)
    w = 0;
  l.model.weights[int(RiskInput::fuel)] = 1;
  return l;
}

// Fuel class 1 west of 15 E, class 2 east of it; covering the lat range given.
void write_fuel(const std::string& path, double north_lat, double south_lat) {
  const int rows = int(std::round((north_lat - south_lat) / 0.0005)) + 1;
  vigil::test::write_test_raster(path, 4326, 14.96, north_lat, 0.0005, 161, rows,
                                 [](double lon, double) { return lon < 15.0 ? 1.0 : 2.0; });
}

}  // namespace

TEST_CASE("fuel hazard by class lands where the classes are", "[fire_risk_layers]") {
  write_fuel("/vsimem/fuel.tif", 45.04, 44.96);
  const GeoRaster r = build_static_fire_risk(fuel_only("/vsimem/fuel.tif"), 45.0, 15.0, 1500);
  CHECK(r.bilinear(45.0, 14.99) == Approx(0.8).margin(1e-6));
  CHECK(r.bilinear(45.005, 15.01) == Approx(0.2).margin(1e-6));
  CHECK(r.flag_at(45.0, 14.99) == 0);
  // The raster is geographic and covers the range: about 1500 m each way.
  CHECK(r.lat0_deg == Approx(45.0 + 1530.0 / 111320).margin(1e-4));
  VSIUnlink("/vsimem/fuel.tif");
}

TEST_CASE("distance to roads combines with fuel by weight", "[fire_risk_layers]") {
  write_fuel("/vsimem/fuel2.tif", 45.04, 44.96);
  write_memory_file(
      "/vsimem/roads.geojson",
      R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{},)"
      R"("geometry":{"type":"LineString","coordinates":[[15.0,44.9],[15.0,45.1]]}}]})");
  FireRiskLayers l = fuel_only("/vsimem/fuel2.tif");
  l.roads = "/vsimem/roads.geojson";
  l.model.weights[int(RiskInput::roads)] = 1;
  const GeoRaster r = build_static_fire_risk(l, 45.0, 15.0, 1500);
  // 0.01 deg east at 45 N is 788 m from the road: road score 1 - 788/2000 = 0.606.
  const double east_m = 0.01 * 111320 * std::cos(45 * M_PI / 180);
  CHECK(r.bilinear(45.0, 15.01) == Approx((0.2 + (1 - east_m / 2000)) / 2).margin(0.01));
  const double west_m = 0.002 * 111320 * std::cos(45 * M_PI / 180);  // 157 m west of the road
  CHECK(r.bilinear(45.0, 14.998) == Approx((0.8 + (1 - west_m / 2000)) / 2).margin(0.01));
  VSIUnlink("/vsimem/fuel2.tif");
  VSIUnlink("/vsimem/roads.geojson");
}

TEST_CASE("where a layer has no data the default stands in and is flagged", "[fire_risk_layers]") {
  write_fuel("/vsimem/fuel3.tif", 45.04, 44.995);  // stops 550 m south of the mast
  const GeoRaster r = build_static_fire_risk(fuel_only("/vsimem/fuel3.tif"), 45.0, 15.0, 1500);
  CHECK(r.bilinear(44.99, 14.99) == Approx(0.5));  // the fuel default, 1.1 km south
  CHECK(r.flag_at(44.99, 14.99) == 1u << int(RiskInput::fuel));
  CHECK(r.flag_at(45.0, 14.99) == 0);
  VSIUnlink("/vsimem/fuel3.tif");
}

TEST_CASE("a fuel class without a hazard is an error naming the class", "[fire_risk_layers]") {
  vigil::test::write_test_raster("/vsimem/fuel4.tif", 4326, 14.96, 45.04, 0.0005, 161, 161,
                                 [](double, double) { return 9.0; });
  CHECK_THROWS_WITH(build_static_fire_risk(fuel_only("/vsimem/fuel4.tif"), 45.0, 15.0, 1500),
                    Catch::Contains("fuel class 9"));
  VSIUnlink("/vsimem/fuel4.tif");
  FireRiskLayers l = fuel_only("/vsimem/none.tif");
  CHECK_THROWS_AS(build_static_fire_risk(l, 45.0, 15.0, 1500), InputError);
}
