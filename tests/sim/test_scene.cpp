// The scene simulator on a terrain built in memory: plumes where the camera model puts them,
// hidden behind ridges, growing as specified; distractors without smoke; determinism.
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vigil/sim/scene.hpp"

using namespace vigil;
using sim::Distractor;

namespace {

// Flat ground at 0 m with a ridge of 200 m at 3 km north; the camera 50 m up, looking north.
struct Fixture {
  maps::SiteTerrain terrain;
  maps::Camera camera;
  maps::PresetMaps maps;
  Fixture()
      : terrain(make()),
        camera(maps::Intrinsics{320, 180, 300, 300, 160, 90, {}}, {0.0, -1.0, 0.0},
               maps::Vec3(0, 0, 50)),
        maps(maps::build_preset_maps(camera, terrain, maps::CastOptions{})) {}
  static maps::SiteTerrain make() {
    maps::HeightField f(maps::GridSpec{-8000, -8000, 20, 801, 801}, 0.0f);
    for (int r = 0; r < f.grid.rows; ++r)
      for (int c = 0; c < f.grid.cols; ++c)
        f.at(c, r) = float(std::max(0.0, 200.0 - 0.4 * std::abs(f.grid.north_of(r) - 3000.0)));
    maps::EarthModel flat;
    flat.curvature = false;
    return maps::make_site_terrain(45.0, 15.0, std::move(f), flat, "analytic");
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

sim::PlumeSpec plume_at(double north_m) {
  sim::PlumeSpec p;
  p.north_m = north_m;
  p.wind_east_m_s = 0.0;
  p.growth_m2_s = 40.0;
  return p;
}

int smoke_pixels(const sim::SimFrame& f) {
  return cv::countNonZero(f.smoke_mask >= 128);
}

}  // namespace

TEST_CASE("a plume appears where the camera model projects its source", "[sim]") {
  const auto& fx = fixture();
  sim::SceneSpec spec;
  spec.plumes = {plume_at(2000)};
  const sim::SceneRenderer renderer(fx.camera, fx.maps, fx.terrain, spec);
  const sim::SimFrame f = renderer.render(30.0);
  REQUIRE(f.smoke);
  const auto source = renderer.project_source(spec.plumes[0]);
  REQUIRE(source.has_value());
  // The lowest rows of the mask sit on the source, within a pixel, column and row.
  int lowest = -1;
  for (int v = f.smoke_mask.rows - 1; v >= 0 && lowest < 0; --v)
    if (cv::countNonZero(f.smoke_mask.row(v) >= 128)) lowest = v;
  REQUIRE(lowest >= 0);
  const cv::Moments m =
      cv::moments(f.smoke_mask.rowRange(std::max(0, lowest - 2), lowest + 1) >= 128, true);
  CHECK(m.m10 / m.m00 == Approx(source->x).margin(1.0));
  CHECK(lowest == Approx(source->y).margin(1.5));
  CHECK(f.smoke_distance_m.value() == Approx(std::hypot(2000.0, 50.0)).epsilon(1e-6));
}

TEST_CASE("a plume behind the ridge has an empty mask while it is hidden", "[sim]") {
  const auto& fx = fixture();
  sim::SceneSpec spec;
  spec.plumes = {plume_at(6000)};
  const sim::SceneRenderer renderer(fx.camera, fx.maps, fx.terrain, spec);
  const sim::SimFrame early = renderer.render(20.0);  // a few tens of metres high: behind the ridge
  CHECK_FALSE(early.smoke);
  CHECK(cv::countNonZero(early.smoke_mask) == 0);
  CHECK_FALSE(early.smoke_distance_m.has_value());
  // Seen over the ridge once it has risen past the line of sight (about 380 m at 6 km).
  spec.plumes[0].rise_m_s = 10.0;  // levels off near 600 m
  const sim::SceneRenderer tall(fx.camera, fx.maps, fx.terrain, spec);
  CHECK(tall.render(120.0).smoke);
}

TEST_CASE("the mask grows with the plume's frontal area", "[sim]") {
  const auto& fx = fixture();
  sim::SceneSpec spec;
  spec.plumes = {plume_at(1500)};
  const sim::SceneRenderer renderer(fx.camera, fx.maps, fx.terrain, spec);
  CHECK(sim::SceneRenderer::frontal_area_m2(spec.plumes[0], 50.0, 1) ==
        Approx(40.0 * 50).epsilon(1e-9));
  const int a10 = smoke_pixels(renderer.render(10.0));
  const int a30 = smoke_pixels(renderer.render(30.0));
  const int a60 = smoke_pixels(renderer.render(60.0));
  CHECK(a10 > 0);
  CHECK(a30 > a10);
  CHECK(a60 > a30);
  CHECK(double(a60) / a30 > 1.4);  // area doubles; overlap of puffs takes some of it
}

TEST_CASE("a distractor-only scene has no smoke pixel", "[sim]") {
  const auto& fx = fixture();
  sim::SceneSpec spec;
  spec.distractors = {
      Distractor::clouds,        Distractor::cloud_shadows,     Distractor::vegetation_sway,
      Distractor::water_glitter, Distractor::illumination_ramp, Distractor::auto_exposure,
      Distractor::mast_shake};
  const sim::SceneRenderer renderer(fx.camera, fx.maps, fx.terrain, spec);
  for (double t : {0.0, 7.0, 33.0}) {
    const auto f = renderer.render(t);
    CHECK_FALSE(f.smoke);
    CHECK(cv::countNonZero(f.smoke_mask) == 0);
  }
  // But the scene changes: the distractors move.
  cv::Mat diff;
  cv::absdiff(renderer.render(0.0).image, renderer.render(33.0).image, diff);
  CHECK(cv::sum(diff)[0] > 1000.0);
}

TEST_CASE("a frame reports the mast shake that moved it", "[sim]") {
  // The shaken frame is the still one moved by shake_px (what `vigil sim` writes into the
  // manifest and `vigil eval` scores the stabiliser against, docs/DATASET.md); a still mast
  // reports none.
  const auto& fx = fixture();
  sim::SceneSpec spec;
  spec.plumes = {plume_at(2000)};
  const sim::SceneRenderer still(fx.camera, fx.maps, fx.terrain, spec);
  spec.distractors = {Distractor::mast_shake};
  const sim::SceneRenderer shaking(fx.camera, fx.maps, fx.terrain, spec);
  cv::Point2d previous;
  for (double t : {5.0, 6.0, 20.0}) {
    CAPTURE(t);
    const auto f = shaking.render(t), g = still.render(t);
    CHECK(g.shake_px == cv::Point2d());
    CHECK(std::abs(f.shake_px.x) <= 1.0);
    CHECK(std::abs(f.shake_px.y) <= 1.0);
    CHECK(f.shake_px != previous);
    previous = f.shake_px;
    cv::Mat moved;
    cv::warpAffine(g.image, moved, cv::Matx23d(1, 0, f.shake_px.x, 0, 1, f.shake_px.y),
                   g.image.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    CHECK(cv::countNonZero(cv::Mat(moved != f.image).reshape(1)) == 0);
  }
}

TEST_CASE("same seed, same bytes, another seed, other bytes", "[sim]") {
  const auto& fx = fixture();
  sim::SceneSpec spec;
  spec.plumes = {plume_at(2000)};
  spec.distractors = {Distractor::clouds, Distractor::mast_shake};
  const sim::SceneRenderer a(fx.camera, fx.maps, fx.terrain, spec),
      b(fx.camera, fx.maps, fx.terrain, spec);
  const auto fa = a.render(12.0), fb = b.render(12.0);
  CHECK(cv::countNonZero(cv::Mat(fa.image != fb.image).reshape(1)) == 0);
  CHECK(cv::countNonZero(fa.smoke_mask != fb.smoke_mask) == 0);
  spec.seed = 2;
  const sim::SceneRenderer c(fx.camera, fx.maps, fx.terrain, spec);
  CHECK(cv::countNonZero(cv::Mat(c.render(12.0).image != fa.image).reshape(1)) > 0);
}

namespace {

// The peak over the frame's member pixels of |Y with smoke - Y without| / Y without, read from
// the 8-bit images of the same scene rendered with and without the plume (no noise, no gain).
double contrast_from_images(const sim::SimFrame& with, const sim::SimFrame& without) {
  cv::Mat1b y_with, y_without;
  cv::cvtColor(with.image, y_with, cv::COLOR_BGR2GRAY);
  cv::cvtColor(without.image, y_without, cv::COLOR_BGR2GRAY);
  double peak = 0;
  for (int v = 0; v < y_with.rows; ++v)
    for (int u = 0; u < y_with.cols; ++u)
      if (with.smoke_mask(v, u) >= 128) {
        const double y0 = std::max(1.0, double(y_without(v, u)));
        peak = std::max(peak, std::abs(double(y_with(v, u)) - y0) / y0);
      }
  return peak;
}

}  // namespace

TEST_CASE("the smoke's apparent contrast is the one its pixels show and falls in haze", "[sim]") {
  const auto& fx = fixture();
  sim::SceneSpec clear;
  clear.noise_sigma_dn = 0;
  const sim::SceneRenderer empty(fx.camera, fx.maps, fx.terrain, clear);
  CHECK(empty.render(40.0).smoke_contrast == 0.0);
  clear.plumes = {plume_at(2000)};
  const sim::SceneRenderer seen(fx.camera, fx.maps, fx.terrain, clear);
  const sim::SimFrame f = seen.render(40.0);
  REQUIRE(f.smoke);
  CHECK(f.smoke_contrast > 0.1);  // bluish white over grass at 2 km, 30 km visibility
  // Against the frames themselves, to the 8-bit rounding of a luma of 100 DN or more.
  CHECK(f.smoke_contrast == Approx(contrast_from_images(f, empty.render(40.0))).margin(0.01));
  // The same plume in a 5-km haze: still smoke (its opacity is the same), much fainter.
  sim::SceneSpec hazy = clear;
  hazy.visibility_m = 5000;
  const sim::SceneRenderer faint(fx.camera, fx.maps, fx.terrain, hazy);
  hazy.plumes.clear();
  const sim::SceneRenderer faint_empty(fx.camera, fx.maps, fx.terrain, hazy);
  const sim::SimFrame g = faint.render(40.0);
  REQUIRE(g.smoke);
  CHECK(g.smoke_contrast < 0.5 * f.smoke_contrast);
  CHECK(g.smoke_contrast > 0.05);
  CHECK(g.smoke_contrast == Approx(contrast_from_images(g, faint_empty.render(40.0))).margin(0.01));
}
