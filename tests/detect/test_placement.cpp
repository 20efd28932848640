// Where an alarm says the smoke rises: the ground point of a plume seen in pieces.
#include <catch2/catch.hpp>

#include "vigil/detect/adaptation.hpp"
#include "vigil/detect/placement.hpp"

using namespace vigil::detect;

namespace {

// A near ridge (rows 40 and below, 600 m) in front of land 12 km away (rows 0-39); latitude
// grows down the rows so a moved ground point shows in it.
SceneMaps ridge_maps() {
  const cv::Size size(96, 96);
  SceneMaps m;
  m.pixel_class = cv::Mat1b(size, 0);
  m.distance_m = cv::Mat1f(size, 12000.0f);
  m.distance_m(cv::Rect(0, 40, 96, 56)).setTo(600.0f);
  m.coverage_m2 = cv::Mat1f(size, 70.0f);
  m.coverage_m2(cv::Rect(0, 40, 96, 56)).setTo(0.2f);
  m.fri = cv::Mat1f(size, 0.6f);
  m.lat_deg.create(size);
  for (int v = 0; v < size.height; ++v)
    m.lat_deg.row(v).setTo(45.0 + v * 1e-4);
  m.lon_deg = cv::Mat1d(size, 15.0);
  return m;
}

// A region filling box, not measured.
Region filled(cv::Rect box) {
  Region r;
  r.bbox = box;
  r.mask = cv::Mat1b(box.size(), 255);
  r.pixel_count = box.area();
  return r;
}

Region measured(const SceneMaps& maps, cv::Rect box) {
  Region r = filled(box);
  REQUIRE(measure_region(maps, r));
  return r;
}

}  // namespace

TEST_CASE("an upper piece of a plume rises where the piece below it stands", "[detect]") {
  const SceneMaps maps = ridge_maps();
  // The piece against the far land (rows 20-29) and the base over the ridge (rows 36-44),
  // 6 rows apart and overlapping in columns.
  Region upper = measured(maps, {10, 20, 6, 10});
  const Region base = measured(maps, {12, 36, 5, 9});
  CHECK(upper.ground_px.value() == cv::Point(10, 29));
  CHECK(upper.ground_distance_m == 12000);
  const double upper_area_m2 = upper.area_min_m2;
  std::vector<Region> regions = {upper, base};
  place_ground_points(maps, regions);
  CHECK(regions[0].ground_px.value() == base.ground_px.value());
  CHECK(regions[0].ground_distance_m == 600);
  CHECK(regions[0].lat_deg.value() == Approx(45.0 + 44 * 1e-4));
  // Only the ground point moves: the region's own area and the base stay as measured.
  CHECK(regions[0].area_min_m2 == upper_area_m2);
  CHECK(regions[1].ground_px.value() == base.ground_px.value());

  SECTION("down a chain of pieces") {
    SceneMaps slope = maps;
    slope.distance_m(cv::Rect(0, 48, 96, 48)).setTo(400.0f);  // nearer still below row 48
    std::vector<Region> chain = {measured(slope, {10, 20, 6, 10}), measured(slope, {12, 36, 5, 9}),
                                 measured(slope, {14, 58, 4, 6})};  // beyond the upper's reach
    place_ground_points(slope, chain);
    CHECK(chain[0].ground_px.value() == cv::Point(14, 63));
    CHECK(chain[1].ground_px.value() == cv::Point(14, 63));
    CHECK(chain[1].ground_distance_m == 400);
  }
  SECTION("not to a region farther than the piece's foot") {
    SceneMaps gap = maps;
    gap.distance_m(cv::Rect(0, 36, 96, 10)).setTo(15000.0f);  // a notch to land beyond
    std::vector<Region> notch = {measured(gap, {10, 20, 6, 10}), measured(gap, {12, 36, 5, 9})};
    place_ground_points(gap, notch);
    CHECK(notch[0].ground_distance_m == 12000);
  }
  SECTION("not to a region too far below or beside it") {
    std::vector<Region> apart = {upper, measured(maps, {12, 60, 5, 9}),
                                 measured(maps, {50, 36, 5, 9})};
    place_ground_points(maps, apart);
    CHECK(apart[0].ground_px.value() == cv::Point(10, 29));
  }
}

TEST_CASE("a region rises where its track's lowest ground point was", "[detect]") {
  const SceneMaps maps = ridge_maps();
  // The base of a lasting plume has faded into the background: its region shows the far land
  // only, while the track once reached the ridge.
  std::vector<Region> regions = {measured(maps, {10, 20, 6, 10})};
  place_ground_points(maps, regions, {cv::Point(12, 43)});
  CHECK(regions[0].ground_px.value() == cv::Point(12, 43));
  CHECK(regions[0].ground_distance_m == 600);
  // A remembered point higher than the region's own is not taken.
  std::vector<Region> higher = {measured(maps, {10, 20, 6, 10})};
  place_ground_points(maps, higher, {cv::Point(12, 22)});
  CHECK(higher[0].ground_px.value() == cv::Point(10, 29));
}

TEST_CASE("a region on the lake rises from the shore below it", "[detect]") {
  // A lake (rows 0-39) behind the shore, the land from row 40 down.
  SceneMaps maps = ridge_maps();
  maps.pixel_class(cv::Rect(0, 0, 96, 40)).setTo(pixel_class::water);
  std::vector<Region> regions = {measured(maps, {10, 20, 6, 17})};  // rows 20-36, on the lake
  CHECK(regions[0].ground_px.value() == cv::Point(10, 36));
  place_ground_points(maps, regions);
  CHECK(regions[0].ground_px.value() == cv::Point(10, 40));
  CHECK(regions[0].ground_distance_m == 600);
  // Glitter beside it on the water, reaching the land, lends it no foot.
  std::vector<Region> with_glitter = {measured(maps, {10, 20, 6, 17}),
                                      measured(maps, {14, 30, 7, 12})};  // rows 30-41
  place_ground_points(maps, with_glitter, {cv::Point(12, 45)});
  CHECK(with_glitter[0].ground_px.value() == cv::Point(10, 40));
  // Farther out on the lake than a plume's pieces reach, it stays where it is.
  std::vector<Region> far_out = {measured(maps, {10, 2, 6, 10})};  // rows 2-11
  place_ground_points(maps, far_out);
  CHECK(far_out[0].ground_px.value() == cv::Point(10, 11));
}

TEST_CASE("a region against the sky is measured as the piece of plume below it", "[detect]") {
  // Sky above row 40, the near ridge (600 m, 0.2 m^2 per pixel) below it.
  SceneMaps maps = ridge_maps();
  maps.pixel_class(cv::Rect(0, 0, 96, 40)).setTo(pixel_class::sky);
  Region body;
  body.bbox = {10, 20, 6, 10};  // rows 20-29, all sky
  body.mask = cv::Mat1b(body.bbox.size(), 255);
  body.pixel_count = body.bbox.area();
  REQUIRE_FALSE(measure_region(maps, body));
  const Region base = measured(maps, {12, 40, 5, 9});  // rows 40-48, 11 rows below
  std::vector<Region> regions = {body, base};
  std::vector<bool> is_measured = {false, true};
  const auto lender = measure_sky_pieces(regions, is_measured);
  CHECK(is_measured[0]);
  CHECK(lender[0] == std::optional<std::size_t>(1));
  CHECK_FALSE(lender[1].has_value());
  CHECK(regions[0].area_min_m2 == Approx(0.2 * 60));
  CHECK(regions[0].distance_median_m == 600);
  CHECK(regions[0].foot_fri == Approx(0.6));
  // The piece's risk, not its standing: the region's own foot is in the sky, so its track does
  // not count the frame as one on land (Track::stood_on_land; a cloud above a band of change on
  // the land would settle there in 20 frames and pass Method 3's sky context).
  CHECK(base.foot_on_land);
  CHECK_FALSE(regions[0].foot_on_land);
  CHECK(regions[0].ground_px.value() == base.ground_px.value());
  CHECK(regions[0].lat_deg.value() == Approx(45.0 + 48 * 1e-4));
  CHECK(regions[1].area_min_m2 == Approx(0.2 * 45));  // the lender keeps its own
  // For the 30 m^2 rule the two are one plume: 105 px at the base's 0.2 m^2, in both.
  const std::vector<double> plume_m2 = plume_areas_m2(regions, lender);
  CHECK(plume_m2[0] == Approx(0.2 * 105));
  CHECK(plume_m2[1] == Approx(0.2 * 105));

  SECTION("not from a region too far below or beside it, nor from another sky region") {
    Region other_sky = body;
    other_sky.bbox = {10, 31, 6, 5};  // rows 31-35, just below, sky too
    other_sky.mask = cv::Mat1b(other_sky.bbox.size(), 255);
    other_sky.pixel_count = other_sky.bbox.area();
    std::vector<Region> apart = {body, measured(maps, {12, 60, 5, 9}),
                                 measured(maps, {50, 40, 5, 9}), other_sky};
    std::vector<bool> apart_measured = {false, true, true, false};
    const auto apart_lender = measure_sky_pieces(apart, apart_measured);
    CHECK_FALSE(apart_measured[0]);
    CHECK_FALSE(apart_measured[3]);
    CHECK(apart[0].area_min_m2 == 0);
    // Each counts its own area alone.
    const std::vector<double> apart_m2 = plume_areas_m2(apart, apart_lender);
    for (std::size_t i = 0; i < apart.size(); ++i)
      CHECK(apart_m2[i] == apart[i].area_min_m2);
  }
  SECTION("not from glitter on water") {
    SceneMaps lake = maps;
    lake.pixel_class(cv::Rect(0, 40, 96, 20)).setTo(pixel_class::water);
    std::vector<Region> on_lake = {body, measured(lake, {12, 40, 5, 9})};
    std::vector<bool> lake_measured = {false, true};
    measure_sky_pieces(on_lake, lake_measured);
    CHECK_FALSE(lake_measured[0]);
  }
}

TEST_CASE("a region against the sky standing on the skyline is measured at the skyline",
          "[detect]") {
  // Sky above row 40, the near ridge (600 m, 0.2 m^2 per pixel) below it; one column of the
  // ridge nearer (0.1 m^2: its smallest coverage is the one taken).
  SceneMaps maps = ridge_maps();
  maps.pixel_class(cv::Rect(0, 0, 96, 40)).setTo(pixel_class::sky);
  maps.coverage_m2(40, 14) = 0.1f;
  maps.distance_m(40, 14) = 420.0f;
  maps.fri(40, 14) = 0.8f;
  // Rows 26-35: its foot 4 px above the skyline, no piece below it.
  std::vector<Region> regions = {filled({10, 26, 6, 10})};
  REQUIRE_FALSE(measure_region(maps, regions[0]));
  std::vector<bool> is_measured = {false};
  measure_on_skyline(maps, regions, is_measured, 8);
  REQUIRE(is_measured[0]);
  CHECK(regions[0].area_min_m2 == Approx(0.1 * 60));
  CHECK(regions[0].distance_median_m == 420);
  CHECK(regions[0].foot_fri == Approx(0.8));
  CHECK(regions[0].foot_coverage_m2 == Approx(0.1));
  CHECK(regions[0].ground_px.value() == cv::Point(14, 40));
  CHECK(regions[0].lat_deg.value() == Approx(45.0 + 40 * 1e-4));
  CHECK_FALSE(regions[0].foot_on_land);  // its own foot is in the sky

  SECTION("not when the skyline lies farther below than the gap, nor with the gap 0") {
    std::vector<Region> high = {filled({10, 20, 6, 10})};  // rows 20-29: 10 px above
    std::vector<bool> high_measured = {false};
    measure_on_skyline(maps, high, high_measured, 8);
    CHECK_FALSE(high_measured[0]);
    CHECK(high[0].area_min_m2 == 0);
    std::vector<bool> off = {false};
    measure_on_skyline(maps, regions, off, 0);
    CHECK_FALSE(off[0]);
  }
  SECTION("not over water: a lake's far shore is no skyline a fire rises behind") {
    SceneMaps lake = maps;
    lake.pixel_class(cv::Rect(0, 40, 96, 20)).setTo(pixel_class::water);
    std::vector<Region> over_lake = {filled({10, 26, 6, 10})};
    std::vector<bool> lake_measured = {false};
    measure_on_skyline(lake, over_lake, lake_measured, 8);
    CHECK_FALSE(lake_measured[0]);
  }
  SECTION("a region measured already keeps its own measure") {
    std::vector<Region> own = {measured(maps, {12, 40, 5, 9})};
    const double own_area_m2 = own[0].area_min_m2;
    std::vector<bool> own_measured = {true};
    measure_on_skyline(maps, own, own_measured, 8);
    CHECK(own[0].area_min_m2 == own_area_m2);
  }
}
