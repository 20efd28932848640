// The fire risk index's pure parts on hand-made grids, with the expected values written out.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "vigil/maps/fire_risk.hpp"

using namespace vigil::maps;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RiskCell cell_of(std::initializer_list<double> v) {
  RiskCell c;
  std::size_t k = 0;
  for (double x : v)
    c.values[k++] = x;
  return c;
}
}  // namespace

TEST_CASE("static index: weighted mean of sub-scores, defaults where data is missing",
          "[fire_risk]") {
  FireRiskModel m;
  for (auto& w : m.weights)
    w = 0;
  m.weights[int(RiskInput::fuel)] = 3;
  m.weights[int(RiskInput::roads)] = 1;
  // Fuel hazard 0.8; a road 500 m away on a 0..2000 m ramp scores 0.75: (3*0.8 + 0.75) / 4.
  std::uint8_t defaulted = 0xff;
  CHECK(static_fire_risk(cell_of({0.8, kNaN, kNaN, kNaN, 500, kNaN, kNaN}), m, &defaulted) ==
        Approx((3 * 0.8 + 0.75) / 4));
  CHECK(defaulted == 0);  // layers with weight 0 are not looked at
  // No fuel data: its default 0.5 stands in, and the bit says so.
  CHECK(static_fire_risk(cell_of({kNaN, kNaN, kNaN, kNaN, 2500, kNaN, kNaN}), m, &defaulted) ==
        Approx((3 * 0.5 + 0.0) / 4));
  CHECK(defaulted == 1u << int(RiskInput::fuel));
}

TEST_CASE("sub-scores: ramps, aspect by hemisphere", "[fire_risk]") {
  FireRiskModel m;
  CHECK(sub_score(RiskInput::slope, 0, m) == 0.0);
  CHECK(sub_score(RiskInput::slope, 17.5, m) == Approx(0.5));
  CHECK(sub_score(RiskInput::slope, 60, m) == 1.0);
  CHECK(sub_score(RiskInput::elevation, 1000, m) == Approx(0.6));
  CHECK(sub_score(RiskInput::settlements, 1500, m) == Approx(0.5));
  CHECK(aspect_hazard(225, m) == Approx(1.0));  // south-west facing
  CHECK(aspect_hazard(45, m) == Approx(0.3));   // north-east facing
  CHECK(aspect_hazard(135, m) == Approx(0.65));
  m.southern_hemisphere = true;
  CHECK(aspect_hazard(315, m) == Approx(1.0));
}

TEST_CASE("slope and aspect of a plane by Horn's method", "[fire_risk]") {
  // Rising 10 m per 100 m to the north: slope atan(0.1) = 5.71 deg, facing south (180 deg).
  HeightField f(GridSpec{-500, -500, 100, 11, 11}, 0.0f);
  for (int r = 0; r < 11; ++r)
    for (int c = 0; c < 11; ++c)
      f.at(c, r) = float(0.1 * f.grid.north_of(r) + 0.0 * c);
  std::vector<float> slope, aspect;
  slope_aspect(f, slope, aspect);
  CHECK(slope[5 * 11 + 5] == Approx(std::atan(0.1) * 180 / M_PI).epsilon(1e-5));
  CHECK(aspect[5 * 11 + 5] == Approx(180.0).margin(1e-4));
  CHECK(std::isnan(slope[0]));  // edge
  // Rising to the east: faces west (270 deg).
  for (int r = 0; r < 11; ++r)
    for (int c = 0; c < 11; ++c)
      f.at(c, r) = float(0.2 * f.grid.east_of(c));
  slope_aspect(f, slope, aspect);
  CHECK(aspect[5 * 11 + 5] == Approx(270.0).margin(1e-4));
}

TEST_CASE("distance transform equals brute force", "[fire_risk]") {
  const GridSpec g{0, 0, 30, 37, 23};
  std::vector<std::uint8_t> mask(g.size(), 0);
  std::mt19937 rng(11);
  for (int k = 0; k < 9; ++k)
    mask[rng() % mask.size()] = 1;
  const auto d = distance_to_mask(g, mask);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      double best = 1e300;
      for (int rr = 0; rr < g.rows; ++rr)
        for (int cc = 0; cc < g.cols; ++cc)
          if (mask[std::size_t(rr) * g.cols + cc])
            best = std::min(best, 30.0 * std::hypot(cc - c, rr - r));
      REQUIRE(d[std::size_t(r) * g.cols + c] == Approx(best).epsilon(1e-6));
    }
  CHECK(std::isinf(distance_to_mask(g, std::vector<std::uint8_t>(g.size(), 0))[5]));
}

TEST_CASE("rasterized polygons and lines", "[fire_risk]") {
  const GridSpec g{0, 0, 10, 20, 20};
  std::vector<std::uint8_t> mask(g.size(), 0);
  rasterize_polygon(g, {{{45, 45}, {105, 45}, {105, 105}, {45, 105}}}, mask);  // cells 5..10
  int set = 0;
  for (auto v : mask)
    set += v;
  CHECK(set == 36);
  CHECK(mask[7 * 20 + 7] == 1);
  CHECK(mask[4 * 20 + 7] == 0);
  std::vector<std::uint8_t> line(g.size(), 0);
  rasterize_polyline(g, {{0, 0}, {190, 190}}, line);
  for (int k = 0; k < 20; ++k)
    CHECK(line[std::size_t(k) * 20 + k] == 1);
}

TEST_CASE("kernel density peaks at 1 on the fires", "[fire_risk]") {
  const GridSpec g{-1000, -1000, 50, 41, 41};
  const auto d = kernel_density(g, {{0, 0}, {500, 0}}, 200);
  CHECK(d[20 * 41 + 20] == Approx(1.0).epsilon(0.01));
  CHECK(d[20 * 41 + 30] == Approx(1.0).epsilon(0.01));
  // Halfway, both kernels at 250 m; normalised by the peak, which the two kernels pull one cell
  // (50 m) inwards from each fire.
  auto k = [](double x) { return std::exp(-0.5 * x * x / (200.0 * 200)); };
  const double peak = k(50) + k(450);
  CHECK(d[20 * 41 + 25] ==
        Approx(2 * std::exp(-0.5 * 250.0 * 250 / (200.0 * 200)) / peak).epsilon(1e-4));
  CHECK(d[0] < 1e-6);
}

TEST_CASE("weather factor and classes", "[fire_risk]") {
  WeatherFactorModel w;
  CHECK(weather_factor(0, w) == Approx(0.3));
  CHECK(weather_factor(25, w) == Approx(0.65));
  CHECK(weather_factor(80, w) == Approx(1.0));
  CHECK(fri_class(0.1) == RiskClass::very_low);
  CHECK(fri_class(0.5) == RiskClass::moderate);
  CHECK(fri_class(0.95) == RiskClass::very_high);
}

TEST_CASE("sampling through ground points: water 0, sky none, outside counted", "[fire_risk]") {
  GeoRaster r;
  r.lat0_deg = 45.01;
  r.lon0_deg = 14.99;
  r.dlat_deg = r.dlon_deg = 0.01;
  r.cols = r.rows = 3;
  r.values = {0.2f, 0.2f, 0.2f, 0.4f, 0.4f, 0.4f, 0.6f, 0.6f, 0.6f};  // rows: 45.01, 45.00, 44.99
  r.flags.assign(9, 0);
  r.flags[4] = 1u << int(RiskInput::fuel);
  PresetMaps g;
  g.width_px = 5;
  g.height_px = 1;
  g.pixel_class = {PixelClass::terrain, PixelClass::terrain, PixelClass::water, PixelClass::sky,
                   PixelClass::terrain};
  g.lat_deg = {45.0, 45.004, 45.0, kNaN, 46.0};
  g.lon_deg = {15.0, 15.0, 15.0, kNaN, 15.0};
  const FriSampling s = sample_fire_risk(g, r, 0.5, 0.25f);
  CHECK(s.fri[0] == Approx(0.4 * 0.5));
  CHECK(s.fri[1] == Approx((0.4 * 0.2 + 0.6 * 0.4) * 0.5));  // 60 % of the way from row 0.2 to 0.4
  CHECK(s.fri[2] == 0.0f);
  CHECK(std::isnan(s.fri[3]));
  CHECK(s.fri[4] == 0.25f);
  CHECK(s.outside == 1);
  CHECK(s.defaulted[int(RiskInput::fuel)] == 2);  // pixels 0 and 1 are nearest the flagged cell
}
