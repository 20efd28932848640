// The ray caster on the real SRTM tile N47E009 from a mast on the Pfänder: hierarchical vs the
// dense reference, reprojection of every ground point, distances against the ECEF chord, and
// visibility against GDAL's own viewshed.
#include <cpl_conv.h>
#include <gdal_alg.h>
#include <gdal_utils.h>
#include <gdalwarper.h>
#include <ogr_spatialref.h>
#include <GeographicLib/UTMUPS.hpp>
#include <catch2/catch.hpp>

#include <cmath>

#include "test_support.hpp"
#include "vigil/maps/dem_loader.hpp"
#include "vigil/maps/preset_maps.hpp"

using namespace vigil::maps;

namespace {

constexpr double kSiteLat = 47.5065, kSiteLon = 9.7802, kGroundM = 1060, kMastM = 12;

struct Fixture {
  std::string dem = vigil::test::shared_data("dem/N47E009.hgt");
  SiteTerrain terrain;
  Camera camera;
  Fixture()
      : terrain(load(dem)),
        // The paper's camera at half resolution (600 x 338) looking west across the lake.
        camera(Intrinsics{600, 338, 711.5, 711.5, 300.0, 169.0, {}}, {250.0, -2.0, 0.0},
               Vec3(0, 0, kGroundM + kMastM)) {}
  static SiteTerrain load(const std::string& dem) {
    TerrainLoadOptions o;
    o.max_range_m = 40000;
    return load_site_terrain({dem}, kSiteLat, kSiteLon, o);
  }
};

#define REQUIRE_DEM_OR_SKIP()                                                                   \
  if (vigil::test::shared_data("dem/N47E009.hgt").empty()) {                                    \
    WARN("SKIPPED: ../shared/data/dem/N47E009.hgt is absent; the real-DEM checks did not run"); \
    return;                                                                                     \
  }

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

const PresetMaps& hierarchical_maps() {
  static const PresetMaps m = build_preset_maps(fixture().camera, fixture().terrain, CastOptions{});
  return m;
}

}  // namespace

TEST_CASE("N47E009: hierarchical caster agrees with the dense reference", "[real_dem]") {
  REQUIRE_DEM_OR_SKIP();
  CastOptions dense;
  dense.traversal = Traversal::dense;
  const PresetMaps& fast = hierarchical_maps();
  const PresetMaps slow = build_preset_maps(fixture().camera, fixture().terrain, dense);
  std::size_t agree = 0, terrain = 0;
  for (std::size_t i = 0; i < fast.pixel_class.size(); ++i) {
    const bool same_class = fast.pixel_class[i] == slow.pixel_class[i];
    const bool ground =
        fast.pixel_class[i] == PixelClass::terrain || fast.pixel_class[i] == PixelClass::water;
    terrain += ground;
    agree += same_class && (!ground || std::abs(fast.distance_m[i] - slow.distance_m[i]) <=
                                           0.005 * slow.distance_m[i]);
  }
  INFO("agreeing pixels: " << agree << " of " << fast.pixel_class.size());
  CHECK(double(agree) >= 0.995 * double(fast.pixel_class.size()));
  CHECK(terrain > fast.pixel_class.size() / 3);  // the view really is of terrain
}

TEST_CASE("N47E009: every ground point reprojects to its pixel", "[real_dem]") {
  REQUIRE_DEM_OR_SKIP();
  const PresetMaps& m = hierarchical_maps();
  const auto& f = fixture();
  const EarthModel& earth = f.terrain.model.earth();
  double worst_px = 0;
  std::size_t checked = 0;
  for (int v = 0; v < m.height_px; ++v)
    for (int u = 0; u < m.width_px; ++u) {
      const std::size_t i = m.index(u, v);
      if (m.pixel_class[i] != PixelClass::terrain) continue;
      const auto en = f.terrain.frame.forward(m.lat_deg[i], m.lon_deg[i]);
      const Vec3 apparent(en.x(), en.y(), m.elevation_m[i] - earth.apparent_drop_m(en.norm()));
      const auto p = f.camera.project(apparent);
      REQUIRE(p.has_value());
      worst_px = std::max(worst_px, (*p - Vec2(u, v)).norm());
      ++checked;
    }
  CHECK(checked > 50000);
  CHECK(worst_px <= 0.5);
}

TEST_CASE("N47E009: slant distances match the ECEF chord", "[real_dem]") {
  REQUIRE_DEM_OR_SKIP();
  const PresetMaps& m = hierarchical_maps();
  const GeoPoint camera{kSiteLat, kSiteLon, kGroundM + kMastM};
  std::size_t checked = 0;
  for (std::size_t i = 0; i < m.pixel_class.size(); i += 97) {
    if (m.pixel_class[i] != PixelClass::terrain) continue;
    const double chord = chord_distance_m(camera, {m.lat_deg[i], m.lon_deg[i], m.elevation_m[i]});
    CHECK(m.distance_m[i] == Approx(chord).epsilon(1e-4));
    ++checked;
  }
  CHECK(checked > 300);
}

TEST_CASE("N47E009: visible ground points are visible in GDAL's viewshed", "[real_dem]") {
  REQUIRE_DEM_OR_SKIP();
  GDALAllRegister();
  // GDAL's viewshed measures in the raster's units: reproject to UTM 32N first (ALGORITHMS.md C.2).
  GDALDatasetH src = GDALOpen(fixture().dem.c_str(), GA_ReadOnly);
  REQUIRE(src);
  OGRSpatialReference utm;
  utm.importFromEPSG(32632);
  char* wkt = nullptr;
  utm.exportToWkt(&wkt);
  GDALDatasetH warped = GDALAutoCreateWarpedVRT(src, nullptr, wkt, GRA_Bilinear, 0.0, nullptr);
  CPLFree(wkt);
  REQUIRE(warped);
  double gt[6], inv[6];
  GDALGetGeoTransform(warped, gt);
  REQUIRE(GDALInvGeoTransform(gt, inv));
  auto cell_of = [&](double lat, double lon) {
    int zone;
    bool north;
    double x, y, px, py;
    GeographicLib::UTMUPS::Forward(lat, lon, zone, north, x, y, 32);
    GDALApplyGeoTransform(inv, x, y, &px, &py);
    return std::pair<int, int>(int(std::floor(px)), int(std::floor(py)));
  };
  int zone;
  bool north;
  double ox, oy;
  GeographicLib::UTMUPS::Forward(kSiteLat, kSiteLon, zone, north, ox, oy, 32);
  GDALRasterBandH band = GDALGetRasterBand(warped, 1);
  const auto [cx, cy] = cell_of(kSiteLat, kSiteLon);
  float cell_height = 0;
  REQUIRE(GDALRasterIO(band, GF_Read, cx, cy, 1, 1, &cell_height, 1, 1, GDT_Float32, 0, 0) ==
          CE_None);
  // -oz is above the DEM cell under the observer: match the camera's absolute height.
  const double observer_height = kGroundM + kMastM - cell_height;
  GDALDatasetH shed =
      GDALViewshedGenerate(band, "MEM", "shed", nullptr, ox, oy, observer_height, 0.0, 255, 0, 1, 2,
                           1.0 - 0.13, GVM_Edge, 40000, nullptr, nullptr, GVOT_NORMAL, nullptr);
  REQUIRE(shed);
  double shed_gt[6], shed_inv[6];
  GDALGetGeoTransform(shed, shed_gt);
  REQUIRE(GDALInvGeoTransform(shed_gt, shed_inv));
  const int w = GDALGetRasterXSize(shed), h = GDALGetRasterYSize(shed);
  std::vector<std::uint8_t> visible(std::size_t(w) * h);
  REQUIRE(GDALRasterIO(GDALGetRasterBand(shed, 1), GF_Read, 0, 0, w, h, visible.data(), w, h,
                       GDT_Byte, 0, 0) == CE_None);

  const PresetMaps& m = hierarchical_maps();
  int sampled = 0, agreed = 0;
  for (std::size_t i = 0; i < m.pixel_class.size(); i += 211) {
    if (m.pixel_class[i] != PixelClass::terrain) continue;
    int z;
    bool n;
    double x, y, px, py;
    GeographicLib::UTMUPS::Forward(m.lat_deg[i], m.lon_deg[i], z, n, x, y, 32);
    GDALApplyGeoTransform(shed_inv, x, y, &px, &py);
    const int c = int(std::floor(px)), r = int(std::floor(py));
    bool seen = false;  // this cell or a neighbour: the two rasters' cells are not aligned
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc)
        if (c + dc >= 0 && r + dr >= 0 && c + dc < w && r + dr < h)
          seen = seen || visible[std::size_t(r + dr) * w + (c + dc)] == 255;
    ++sampled;
    agreed += seen;
  }
  GDALClose(shed);
  GDALClose(warped);
  GDALClose(src);
  INFO("visible in GDAL's viewshed: " << agreed << " of " << sampled);
  CHECK(sampled > 200);
  CHECK(double(agreed) >= 0.95 * sampled);
}
