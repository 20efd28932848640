// The ray caster on terrains built in memory, with exact expectations. Every case runs both
// traversals: the hierarchical one must agree with the dense reference, and both with the maths.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "vigil/maps/preset_maps.hpp"

using namespace vigil::maps;

namespace {

constexpr double kDeg = M_PI / 180.0;

HeightField grid_of(double half_m, double spacing_m,
                    const std::function<double(double, double)>& h) {
  const int n = int(std::round(2 * half_m / spacing_m)) + 1;
  HeightField f(GridSpec{-half_m, -half_m, spacing_m, n, n}, 0.0f);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      f.at(c, r) = float(h(f.grid.east_of(c), f.grid.north_of(r)));
  return f;
}

EarthModel flat_earth() {
  EarthModel e;
  e.curvature = false;
  return e;
}

SiteTerrain terrain_of(HeightField f, const EarthModel& earth = flat_earth()) {
  return make_site_terrain(45.0, 15.0, std::move(f), earth, "analytic");
}

Intrinsics small_camera() {
  return {160, 90, 150.0, 150.0, 80.0, 45.0, {}};
}

// Casts one ray both ways and checks that they agree.
RayHit cast_both(const SiteTerrain& t, const Vec3& origin, const Vec3& dir,
                 double range_m = 40000) {
  const RayHit fast = t.model.cast(origin, dir.normalized(), range_m);
  const RayHit dense = t.model.cast_dense(origin, dir.normalized(), range_m);
  REQUIRE(fast.outcome == dense.outcome);
  if (fast.outcome == RayOutcome::terrain) REQUIRE(fast.t_m == Approx(dense.t_m).epsilon(1e-9));
  return fast;
}

Vec3 direction(double pan_deg, double elevation_deg) {
  return {std::sin(pan_deg * kDeg) * std::cos(elevation_deg * kDeg),
          std::cos(pan_deg * kDeg) * std::cos(elevation_deg * kDeg),
          std::sin(elevation_deg * kDeg)};
}

}  // namespace

TEST_CASE("flat plane: distance = h / sin(depression), coverage = z^2 / (fx fy)", "[raycast]") {
  const double h = 100.0;
  const SiteTerrain t = terrain_of(grid_of(5000, 50, [](double, double) { return 0.0; }));
  Intrinsics k = small_camera();
  k.fy_px = 170.0;  // non-square pixels: coverage is the product of both axes
  const Camera cam(k, {30.0, -20.0, 0.0}, Vec3(0, 0, h));
  CastOptions options;
  options.max_range_m = 4500;
  const PresetMaps m = build_preset_maps(cam, t, options);
  int checked = 0;
  for (int v = 0; v < k.height_px; v += 7)
    for (int u = 0; u < k.width_px; u += 9) {
      const Vec3 d = cam.ray_direction(u, v);
      const std::size_t i = m.index(u, v);
      const double expected = h / -d.z();
      if (d.z() >= 0 || expected * std::hypot(d.x(), d.y()) / 1.0 > 4400) continue;
      REQUIRE(m.pixel_class[i] == PixelClass::terrain);
      CHECK(m.distance_m[i] == Approx(expected).epsilon(1e-6));
      const double z_c = expected * d.dot(cam.forward());  // depth along the optical axis
      CHECK(m.coverage_m2[i] == Approx(z_c * z_c / (k.fx_px * k.fy_px)).epsilon(1e-5));
      CHECK(m.elevation_m[i] == Approx(0.0).margin(1e-3));
      ++checked;
    }
  CHECK(checked > 50);
}

TEST_CASE("rays above the horizon over a flat plane are sky", "[raycast]") {
  const SiteTerrain t = terrain_of(grid_of(2000, 50, [](double, double) { return 0.0; }));
  CHECK(cast_both(t, Vec3(0, 0, 10), direction(0, 5)).outcome == RayOutcome::sky);
  CHECK(cast_both(t, Vec3(0, 0, 10), direction(123, 0)).outcome == RayOutcome::sky);
}

TEST_CASE("a downward ray that runs out of range is beyond", "[raycast]") {
  const SiteTerrain t = terrain_of(grid_of(5000, 50, [](double, double) { return 0.0; }));
  // It would meet the plane at 1000 / tan(1 deg) = 57 km, past both the range and the grid.
  CHECK(cast_both(t, Vec3(0, 0, 1000), direction(10, -1), 4000).outcome == RayOutcome::beyond);
}

TEST_CASE("a wall: a horizontal ray meets a steep ramp where the ramp has its height",
          "[raycast]") {
  // Ground at 0 up to north = 1000 m, a ramp to 500 m over one 10 m cell, a plateau behind.
  const SiteTerrain t = terrain_of(grid_of(3000, 10, [](double, double n) {
    return n <= 1000 ? 0.0 : n >= 1010 ? 500.0 : (n - 1000) * 50.0;
  }));
  const RayHit hit = cast_both(t, Vec3(0, 0, 100), direction(0, 0));
  REQUIRE(hit.outcome == RayOutcome::terrain);
  CHECK(hit.t_m == Approx(1002.0).epsilon(1e-9));  // 100 m up the 50 m/m ramp
  // Looking at it obliquely, the same wall is farther by 1/cos(pan).
  const RayHit oblique = cast_both(t, Vec3(0, 0, 100), direction(30, 0));
  CHECK(oblique.t_m == Approx(1002.0 / std::cos(30 * kDeg)).epsilon(1e-6));
}

TEST_CASE("a cone: rays towards the apex meet its flank at the expected radius", "[raycast]") {
  // h = 600 - 0.3 r around (0, 3000); a horizontal ray at 150 m meets it where r = 1500.
  const SiteTerrain t = terrain_of(grid_of(6000, 5, [](double e, double n) {
    return std::max(0.0, 600.0 - 0.3 * std::hypot(e, n - 3000));
  }));
  const RayHit hit = cast_both(t, Vec3(0, 0, 150), direction(0, 0));
  REQUIRE(hit.outcome == RayOutcome::terrain);
  CHECK(hit.t_m == Approx(1500.0).margin(0.5));  // bilinear facets of a 5 m grid, near the axis
  // Seen from the side, the silhouette: a ray passing 2000 m from the axis at 150 m misses.
  CHECK(cast_both(t, Vec3(-2000, 0, 150), direction(0, 0)).outcome == RayOutcome::sky);
}

TEST_CASE("a pit: from its floor the wall is seen below the rim and the sky above it",
          "[raycast]") {
  // Ground at 0, a pit of depth 60 m and radius 200 m with walls 10 m wide.
  auto pit = [](double e, double n) {
    const double r = std::hypot(e, n);
    return r <= 200 ? -60.0 : r >= 210 ? 0.0 : -60.0 + 6.0 * (r - 200);
  };
  const SiteTerrain t = terrain_of(grid_of(1000, 2, pit));
  const Vec3 eye(0, 0, -55);
  const double rim_elevation_deg = std::atan2(55.0, 210.0) / kDeg;  // 14.7 deg
  const RayHit wall = cast_both(t, eye, direction(77, 0));
  REQUIRE(wall.outcome == RayOutcome::terrain);
  CHECK(wall.t_m ==
        Approx(200.0 + 5.0 / 6.0).margin(0.5));  // -55 m at r = 200.83; bilinear on a 2 m grid
  CHECK(cast_both(t, eye, direction(200, rim_elevation_deg - 1)).outcome == RayOutcome::terrain);
  CHECK(cast_both(t, eye, direction(200, rim_elevation_deg + 1)).outcome == RayOutcome::sky);
}

TEST_CASE("a ridge hides the valley behind it", "[raycast]") {
  // North profile: flat to 2500, ridge of 200 m at 3000, valley floor at 0 from 3500 to 6000,
  // then a slope of 0.5. From 50 m, the line over the ridge top (slope 0.05) clears the valley
  // and meets the far slope only beyond north = 6777 m.
  auto profile = [](double, double n) {
    if (n >= 2500 && n <= 3500) return 200.0 - 0.4 * std::abs(n - 3000);
    if (n > 6000) return 0.5 * (n - 6000);
    return 0.0;
  };
  const SiteTerrain t = terrain_of(grid_of(12000, 10, profile));
  const Camera cam(small_camera(), {0.0, 0.0, 0.0}, Vec3(0, 0, 50));
  const PresetMaps m = build_preset_maps(cam, t, CastOptions{});
  const LocalFrame& frame = t.frame;
  int hidden_hits = 0, far_hits = 0;
  for (std::size_t i = 0; i < m.pixel_class.size(); ++i) {
    if (m.pixel_class[i] != PixelClass::terrain) continue;
    const double north = frame.forward(m.lat_deg[i], m.lon_deg[i]).y();
    if (north > 3001 && north < 6770) ++hidden_hits;
    if (north > 6777) ++far_hits;
  }
  CHECK(hidden_hits == 0);
  CHECK(far_hits > 100);
}

TEST_CASE("earth curvature: over a sea the horizon dips and hits follow the parabola",
          "[raycast]") {
  EarthModel earth;
  earth.radius_m = 6371000.0;
  earth.refraction_k = 0.13;
  const SiteTerrain t = terrain_of(grid_of(40000, 100, [](double, double) { return 0.0; }), earth);
  const double h = 50.0, re = earth.radius_m / (1 - earth.refraction_k);
  const double dip_deg = std::sqrt(2 * h / re) / kDeg;  // apparent dip of the horizon, 0.207 deg
  CHECK(cast_both(t, Vec3(0, 0, h), direction(40, -0.9 * dip_deg)).outcome != RayOutcome::terrain);
  // Below the dip, the ray meets the apparent sea where h - s tan(a) = -s^2 / (2 Re).
  for (double depression_deg : {0.3, 0.5, 1.0}) {
    const RayHit hit = cast_both(t, Vec3(0, 0, h), direction(40, -depression_deg));
    REQUIRE(hit.outcome == RayOutcome::terrain);
    const double a = std::tan(depression_deg * kDeg);
    const double s = (a - std::sqrt(a * a - 2 * h / re)) * re;
    CHECK(hit.t_m * std::cos(depression_deg * kDeg) == Approx(s).epsilon(2e-3));
  }
}

TEST_CASE("no-data cells end rays as beyond, and a rising clear ray as sky", "[raycast]") {
  HeightField f = grid_of(2000, 20, [](double, double) { return 0.0; });
  for (int r = 0; r < f.grid.rows; ++r)
    for (int c = 0; c < f.grid.cols; ++c)
      if (f.grid.east_of(c) > 500) f.at(c, r) = kNoData;
  const SiteTerrain t = terrain_of(std::move(f));
  const RayHit east = cast_both(t, Vec3(0, 0, 100), direction(90, -1));
  CHECK(east.outcome == RayOutcome::beyond);
  CHECK(east.t_m == Approx(500.0 / std::cos(1 * kDeg))
                        .margin(1.0));  // entering the first cell with a no-data post
  CHECK(cast_both(t, Vec3(0, 0, 100), direction(90, 2)).outcome == RayOutcome::sky);
  CHECK(cast_both(t, Vec3(0, 0, 100), direction(270, -5)).outcome == RayOutcome::terrain);
}

TEST_CASE("hierarchical and dense traversals agree on rough terrain", "[raycast]") {
  auto rough = [](double e, double n) {
    return 300 * std::sin(e / 700.0) * std::cos(n / 1100.0) + 80 * std::sin(e / 130.0 + n / 170.0) +
           150;
  };
  const SiteTerrain t = terrain_of(grid_of(8000, 25, rough));
  int hits = 0;
  for (int pan = 0; pan < 360; pan += 7)
    for (double elevation = -12; elevation < 4; elevation += 0.7) {
      const RayHit hit = cast_both(t, Vec3(0, 0, 700), direction(pan + 0.37, elevation), 7500);
      hits += hit.outcome == RayOutcome::terrain;
    }
  CHECK(hits > 500);
}
