// The §5 adaptations and the shared image measurements, on frames and maps built in code.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <optional>

#include "expect_error.hpp"
#include "scenes.hpp"
#include "vigil/detect/adaptation.hpp"
#include "vigil/detect/background.hpp"
#include "vigil/detect/image_ops.hpp"

using namespace vigil::detect;
using vigil::test::flat_maps;

namespace {

Region rect_region(int width_px, int height_px, int y = 10) {
  Region r;
  r.bbox = {10, y, width_px, height_px};
  r.mask = cv::Mat1b(height_px, width_px, 255);
  r.pixel_count = width_px * height_px;
  return r;
}

Region square_region(int side_px) {
  return rect_region(side_px, side_px);
}

// Frames of a static scene, then the same with a weak brightening of `step` grey levels.
cv::Mat1b foreground_after_step(cv::Size size, const cv::Mat1f& scale, double step,
                                bool gain_compensation) {
  CollinsBackground background({0.9, 0.995, 5.0, 6.0, 3.0, 60.0, true, gain_compensation});
  cv::Mat1b fg;
  for (int k = 0; k < 60; ++k)
    background.apply(cv::Mat1b(size, 100), scale, fg);  // T settles at its 3-grey floor
  background.apply(cv::Mat1b(size, std::uint8_t(100 + step)), scale, fg);
  return fg;
}

}  // namespace

TEST_CASE("the motion threshold: the same weak motion is found far and not near", "[detect]") {
  const cv::Size size(100, 20);
  const auto maps = flat_maps(size, 1.0);  // 1 km at the left, 10 km at the right
  const ParameterMaps p = build_parameter_maps(maps, size, {}, {}, true);
  CHECK(p.threshold_scale(0, 0) == Approx(1.10));   // nearest: +10 %
  CHECK(p.threshold_scale(0, 99) == Approx(0.90));  // farthest: -10 %
  // Linear in log distance: column 50 is at 1000 + 9000 * 50 / 99 = 5545 m, g = 1 - 2 log10(5.545).
  CHECK(p.threshold_scale(0, 50) == Approx(1.0 + 0.1 * (1 - 2 * std::log10(5.5454545))));
  // T = 3 grey: a 3-grey step is above 0.9 T (far) and below 1.1 T (near).
  // (The step is the whole frame here, so the exposure compensation is off.)
  const cv::Mat1b fg = foreground_after_step(size, p.threshold_scale, 3.0, false);
  CHECK(fg(10, 95) == 255);
  CHECK(fg(10, 5) == 0);
  // Without the adaptation there is no scale map (one everywhere) and the step is seen alike.
  AdaptationSwitches off = AdaptationSwitches::none();
  const ParameterMaps flat = build_parameter_maps(maps, size, off, {}, true);
  CHECK(flat.threshold_scale.empty());
  CHECK_FALSE(flat.blur_active);
  const cv::Mat1b same = foreground_after_step(size, cv::Mat1f(), 3.0, false);
  CHECK(cv::countNonZero(same) == 0);  // 3 grey is not above T = 3 anywhere
  CHECK(cv::countNonZero(foreground_after_step(size, cv::Mat1f(), 4.0, false)) == size.area());
}

TEST_CASE("the motion adaptation marks the far ground where the thin-change box is wide",
          "[detect]") {
  const cv::Size size(100, 20);
  auto maps = flat_maps(size, 1.0);  // 1 km at the left, 10 km at the right
  maps.pixel_class.rowRange(0, 5).setTo(pixel_class::sky);
  maps.distance_m.rowRange(0, 5).setTo(std::numeric_limits<float>::quiet_NaN());
  // The default, 8 km. Column u lies at 1000 + 9000 u / 99 m: 8 km from u = 77 on; the sky is
  // not far ground.
  const ParameterMaps p = build_parameter_maps(maps, size, {}, {}, true);
  REQUIRE(p.far_ground.size() == 20);
  for (int v = 0; v < 20; ++v) {
    CAPTURE(v);
    const auto& runs = p.far_ground[std::size_t(v)];
    if (v < 5) {
      CHECK(runs.empty());
    } else {
      REQUIRE(runs.size() == 1);
      CHECK(runs[0] == cv::Range(77, 100));
    }
  }
  // From 9.5 km: column 94 on.
  AdaptationParams from_9_5_km;
  from_9_5_km.far_thin_box_from_m = 9500;
  CHECK(build_parameter_maps(maps, size, {}, from_9_5_km, true).far_ground[10][0] ==
        cv::Range(94, 100));
  CHECK(build_parameter_maps(maps, size, AdaptationSwitches::none(), {}, true).far_ground.empty());
}

TEST_CASE("the sway band lies along a near crest or skyline, not where the blur starts on a slope",
          "[detect]") {
  // Columns 0-9: land 5 km away above row 20, a hill 100 m away from it down; 10-19: sky above
  // the same hill; 20-29: one slope, 1000 m at row 0 to 50 m at row 39, 8 % nearer a row. With
  // f = 1000 px a sway of 0.5 m spans 5 px at 100 m (blur radius 2), less than 1 px at 5 km, and
  // the blur starts on the slope at 200 m.
  const cv::Size size(30, 40);
  auto maps = flat_maps(size, 1.0);
  maps.focal_length_px = 1000;
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u)
      maps.distance_m(v, u) = u >= 20   ? float(1000 * std::pow(0.05, v / 39.0))
                              : v >= 20 ? 100.0f
                                        : 5000.0f;
  maps.pixel_class(cv::Rect(10, 0, 10, 20)).setTo(pixel_class::sky);
  maps.distance_m(cv::Rect(10, 0, 10, 20)).setTo(std::numeric_limits<float>::quiet_NaN());
  const ParameterMaps p = build_parameter_maps(maps, size, {}, {}, true);
  REQUIRE(p.blur_radius_px(25, 5) == 2);
  REQUIRE(p.sway_band.size() == std::size_t(size.height));
  for (int v = 0; v < size.height; ++v) {
    CAPTURE(v);
    const bool in_band = v >= 18 && v <= 22;  // within the sway's 2 px of the edge, row 20
    CHECK(in_runs(p.sway_band, {5, v}) == in_band);
    CHECK(in_runs(p.sway_band, {15, v}) == in_band);
    CHECK_FALSE(in_runs(p.sway_band, {25, v}));
  }
  AdaptationSwitches no_blur;
  no_blur.blur = false;
  CHECK(build_parameter_maps(maps, size, no_blur, {}, true).sway_band.empty());
  CHECK(build_parameter_maps(maps, size, {}, {}, false).sway_band.empty());  // Method 2
}

TEST_CASE("the motion adaptation slows the background in proportion to the distance", "[detect]") {
  const cv::Size size(100, 20);
  auto maps = flat_maps(size, 1.0);  // 1 km at the left, 10 km at the right
  maps.pixel_class.rowRange(0, 5).setTo(pixel_class::sky);
  maps.distance_m.rowRange(0, 5).setTo(std::numeric_limits<float>::quiet_NaN());
  const AdaptationParams defaults;
  const auto scale_of = [](const ParameterMaps& p, int u, int v) {
    for (const ValueRun& run : p.background_time_scale[std::size_t(v)])
      if (run.columns.start <= u && u < run.columns.end) return double(run.value);
    return 1.0;  // no run: the base
  };
  const ParameterMaps p = build_parameter_maps(maps, size, {}, defaults, true);
  REQUIRE(p.background_time_scale.size() == 20);
  for (int v = 0; v < 5; ++v)
    CHECK(p.background_time_scale[std::size_t(v)].empty());  // the sky keeps the base
  // Column u lies at 1000 + 9000 u / 99 m: the scale is D / 4 km within 1-2.5x, in 0.05 steps.
  for (int u = 0; u < size.width; ++u) {
    const double d = 1000.0 + 9000.0 * u / 99;
    const double expected = std::round(std::clamp(d / defaults.slow_background_from_m, 1.0,
                                                  defaults.slow_background_max) /
                                       kTimeScaleStep) *
                            kTimeScaleStep;
    CAPTURE(u, d);
    CHECK(scale_of(p, u, 12) == Approx(expected).margin(1e-6));
  }
  CHECK(scale_of(p, 10, 12) == 1.0);                       // 1.9 km
  CHECK(scale_of(p, 55, 12) == Approx(1.5).margin(1e-6));  // 6 km
  CHECK(scale_of(p, 99, 12) == Approx(2.5).margin(1e-6));  // 10 km: the cap
  // Off: without the motion adaptation, or with a cap of 1.
  CHECK(build_parameter_maps(maps, size, AdaptationSwitches::none(), {}, true)
            .background_time_scale.empty());
  AdaptationParams no_cap;
  no_cap.slow_background_max = 1;
  CHECK(build_parameter_maps(maps, size, {}, no_cap, true).background_time_scale.empty());
}

TEST_CASE("value_runs keeps each row's stretches of one value other than the skipped one",
          "[detect]") {
  cv::Mat1f values(2, 8, 1.0f);
  values(0, 2) = values(0, 3) = 1.5f;
  values(0, 4) = 2.0f;
  values(0, 7) = 1.5f;
  const ValueRuns runs = value_runs(values, 1.0f);
  REQUIRE(runs.size() == 2);
  REQUIRE(runs[0].size() == 3);
  CHECK(runs[0][0].columns == cv::Range(2, 4));
  CHECK(runs[0][0].value == 1.5f);
  CHECK(runs[0][1].columns == cv::Range(4, 5));
  CHECK(runs[0][1].value == 2.0f);
  CHECK(runs[0][2].columns == cv::Range(7, 8));  // a run that ends the row
  CHECK(runs[1].empty());                        // all skipped
}

TEST_CASE("in_runs finds a pixel in its row's runs only", "[detect]") {
  cv::Mat1b mask(3, 10, std::uint8_t(0));
  mask(cv::Rect(2, 1, 3, 1)).setTo(255);  // row 1, columns 2-4
  mask(cv::Rect(8, 1, 2, 1)).setTo(255);  // and 8-9
  const ColumnRuns runs = column_runs(mask);
  CHECK(in_runs(runs, {2, 1}));
  CHECK(in_runs(runs, {4, 1}));
  CHECK(in_runs(runs, {9, 1}));
  CHECK_FALSE(in_runs(runs, {5, 1}));  // between the runs
  CHECK_FALSE(in_runs(runs, {3, 0}));  // another row
  CHECK_FALSE(in_runs(runs, {3, 7}));  // beyond the rows
  CHECK_FALSE(in_runs({}, {3, 1}));    // no runs
}

TEST_CASE("the adaptations' parameters are set by name, and unknown names are refused",
          "[detect]") {
  AdaptationParams params;
  ParamTable table = params.table();
  // Every number of the struct has a name: the table holds as many as the struct's doubles.
  CHECK(table.values().size() * sizeof(double) == sizeof(AdaptationParams));
  table.apply({{"far_thin_box_from_m", 9500}, {"far_thin_box_px", 25}, {"fri_min", 0.4}});
  CHECK(params.far_thin_box_from_m == 9500);
  CHECK(params.far_thin_box_px == 25);
  CHECK(params.fri_min == 0.4);
  CHECK(params.blur_max_px == AdaptationParams{}.blur_max_px);
  // Set by name, the start moves the far ground as the field does.
  const cv::Size size(100, 20);
  const auto maps = flat_maps(size, 1.0);  // 1 km at the left, 10 km at the right
  CHECK(build_parameter_maps(maps, size, {}, params, true).far_ground[10][0] == cv::Range(94, 100));
  CHECK_THROWS_WITH(table.set("far_box", 1), Catch::Contains("unknown parameter 'far_box'") &&
                                                 Catch::Contains("far_thin_box_px"));
  CHECK_THROWS_WITH(table.set("fri_min", std::nan("")), Catch::Contains("finite"));
}

TEST_CASE("the motion threshold is not lowered next to a skyline or a crest in front of far land",
          "[detect]") {
  // Sky in rows 0-9; below it ground 1 km away in columns 0-49 and 10 km away in 50-99.
  const cv::Size size(100, 40);
  auto maps = flat_maps(size, 1.0);
  maps.pixel_class.rowRange(0, 10).setTo(1);
  maps.distance_m.colRange(0, 50).setTo(1000.0f);
  maps.distance_m.colRange(50, 100).setTo(10000.0f);
  const ParameterMaps p = build_parameter_maps(maps, size, {}, {}, true);
  const cv::Mat1f& scale = p.threshold_scale;
  CHECK(scale(30, 90) == Approx(0.90));  // far ground, 5 px and more from any edge
  CHECK(scale(2, 90) == Approx(0.90));   // sky away from the skyline
  CHECK(scale(8, 90) == Approx(1.00));   // sky 2 px above the skyline
  CHECK(scale(11, 90) == Approx(1.00));  // ground 2 px below it
  CHECK(scale(12, 90) == Approx(0.90));  // 3 px below: no longer an edge
  CHECK(scale(30, 51) == Approx(1.00));  // far ground 2 px beside the near crest
  CHECK(scale(30, 48) == Approx(1.10));  // the crest itself keeps its +10 %
  // The same 3-grey step (T at its 3-grey floor) is motion on far ground, not at the skyline.
  const cv::Mat1b fg = foreground_after_step(size, scale, 3.0, false);
  CHECK(fg(30, 90) == 255);
  CHECK(fg(11, 90) == 0);
  CHECK(fg(30, 51) == 0);
  // Without the edge rule the skyline is as sensitive as the rest of the far ground.
  AdaptationParams no_edges;
  no_edges.edge_radius_px = 0;
  const ParameterMaps plain = build_parameter_maps(maps, size, {}, no_edges, true);
  CHECK(plain.threshold_scale(11, 90) == Approx(0.90));
  CHECK(plain.threshold_scale(30, 51) == Approx(0.90));
}

TEST_CASE("how long smoke can hold still grows with its distance and the method's cell size",
          "[detect]") {
  const AdaptationParams params;  // 8 cells at 0.5 m/s
  // 4.6 km through a 1423-px lens: a pixel is 3.2 m, eight of them take smoke 51.5 s.
  CHECK(longest_still_s(4578, 1423, 1, 8, params) == Approx(8 * 4578.0 / 1423 / 0.5));
  CHECK(longest_still_s(4578, 1423, 1, 8, params) == Approx(51.47).epsilon(0.001));
  CHECK(longest_still_s(12000, 1423, 1, 8, params) == Approx(134.9).epsilon(0.001));
  CHECK(longest_still_s(4578, 1423, 4, 8, params) == Approx(4 * 51.47).epsilon(0.001));  // bins
  CHECK(longest_still_s(12000, 1423, 1, 2, params) == Approx(134.9 / 4).epsilon(0.001));
  // Without a focal length (or a distance) the rule cannot say, and never releases.
  CHECK(std::isinf(longest_still_s(4578, 0, 1, 8, params)));
  CHECK(std::isinf(longest_still_s(0, 1423, 1, 8, params)));
  CHECK(std::isinf(longest_still_s(4578, 1423, 1, 0, params)));  // 0 cells: no release
}

TEST_CASE("an exposure step over the whole frame is not motion, the same step in a part is",
          "[detect]") {
  const cv::Mat1f ones(cv::Size(100, 100), 1.0f);
  CHECK(cv::countNonZero(foreground_after_step(ones.size(), ones, 20.0, true)) == 0);
  CHECK(cv::countNonZero(foreground_after_step(ones.size(), ones, 20.0, false)) == 100 * 100);
  CollinsBackground background({});
  cv::Mat1b fg, frame(100, 100, std::uint8_t(100));
  for (int k = 0; k < 30; ++k)
    background.apply(frame, ones, fg);
  frame(cv::Rect(40, 40, 10, 10)).setTo(120);  // 1 % of the frame brightens by 20
  background.apply(frame, ones, fg);
  CHECK(cv::countNonZero(fg) == 100);
  CHECK(fg(45, 45) == 255);
}

namespace {

// Foreground pixels of `counted` summed over frames 61-119 of 120 frames of noise (97-103:
// sensor noise of +-3 grey) of the given size, with `lifted` raised by lift_grey(k) grey on
// frame k.
template <class Lift>
int ramp_foreground_frames(CollinsBackground& background, cv::Size size, cv::Rect lifted,
                           cv::Rect counted, Lift lift_grey) {
  cv::RNG rng(5);
  cv::Mat1b fg;
  int pixel_frames = 0;
  for (int k = 0; k < 120; ++k) {
    cv::Mat1b frame(size);
    rng.fill(frame, cv::RNG::UNIFORM, 97, 104);
    frame(lifted) += lift_grey(k);
    background.apply(frame, cv::Mat1f(), fg);
    if (k > 60) pixel_frames += cv::countNonZero(fg(counted));
  }
  return pixel_frames;
}

// 1.2 grey a frame for 15 frames from frame 60 on, then held: a far, calm plume's column.
int ramp_of_15_frames(int k) {
  return int(std::lround(1.2 * std::clamp(k - 60, 0, 15)));
}

}  // namespace

TEST_CASE("Collins' threshold outruns a slow brightening, the rise-limited one does not",
          "[detect]") {
  // Method 3's background; a pixel block brightens by 1.2 grey a frame for 15 frames (a far,
  // calm plume's column coming through the haze), then stays. Collins' threshold follows
  // c |I - B| = 5x the lag of the background behind the ramp and stays above the lag for good;
  // limited to rise 2x the threshold per update it cannot.
  const auto foreground_frames = [](double rise_max) {
    CollinsParams p{0.95, 0.995, 5.0, 6.0, 2.0, 60.0, true};
    p.rise_max = rise_max;
    CollinsBackground background(p);
    const cv::Rect block(8, 5, 4, 10);
    return ramp_foreground_frames(background, {20, 20}, block, block, ramp_of_15_frames);
  };
  // Of the block's 40 pixels over 59 frames: Collins' threshold lets through noise specks only.
  CHECK(foreground_frames(0) <= 10);
  CHECK(foreground_frames(2) >= 200);
}

TEST_CASE("a slower background keeps a slow brightening in the foreground", "[detect]") {
  // Method 3's background and thin-change test; a 3-px column brightens by 1 grey every 3
  // frames for 45 frames (a far plume's edge coming through the haze), then stays. Where it is
  // not foreground the background follows it at (1 - alpha) / scale a frame, so the lag of B
  // behind the ramp is the ramp's rate times the time constant: 7 grey at the base's 20 frames,
  // 17 at 2.5x that (CollinsBackground::set_time_scale).
  const auto foreground_frames = [](float time_scale) {
    CollinsParams p{0.95, 0.995, 5.0, 6.0, 2.0, 60.0, true};
    p.thin_width_px = 9;
    p.thin_rise_max = 1.25;
    CollinsBackground background(p);
    if (time_scale > 0) background.set_time_scale(value_runs(cv::Mat1f(20, 20, time_scale), 1.0f));
    const cv::Rect column(9, 5, 3, 10);
    return ramp_foreground_frames(background, {20, 20}, column, column,
                                  [](int k) { return std::clamp(k - 60, 0, 45) / 3; });
  };
  // Of the column's 30 pixels over 59 frames (253 and 627 when written).
  const int base = foreground_frames(0), slow = foreground_frames(2.5f);
  CAPTURE(base, slow);
  CHECK(foreground_frames(1.0f) == base);  // a scale of one is the base background
  CHECK(base > 0);
  CHECK(slow >= 2 * base);
}

TEST_CASE("the thin-change test's wide box finds a column wider than the base box", "[detect]") {
  // Method 3's background and thin-change test; a 15-px column brightens by 1.2 grey a frame for
  // 15 frames (a far plume wider than the 9-px box), then stays. Its centre's 9-px box lies
  // inside it, so there its change cancels in the box's mean; a 19-px box reaches past its
  // edges. The wide box applies where its runs say (ParameterMaps::far_ground).
  // centre: the 3 px whose 9-px boxes stay 2 px inside the column.
  const cv::Rect column(40, 1, 15, 4), centre(46, 1, 3, 4);
  const auto centre_pixel_frames = [&](bool wide) {
    CollinsParams p{0.95, 0.995, 5.0, 6.0, 2.0, 60.0, true};
    p.thin_width_px = 9;
    p.thin_rise_max = 1.25;
    CollinsBackground background(p);
    if (wide) {
      cv::Mat1b far(6, 103, std::uint8_t(0));
      far(cv::Rect(30, 0, 40, 6)).setTo(255);
      background.set_wide_box(column_runs(far), 19);
    }
    return ramp_foreground_frames(background, {103, 6}, column, centre, ramp_of_15_frames);
  };
  // Of the centre's 12 pixels over 59 frames.
  CHECK(centre_pixel_frames(false) == 0);
  CHECK(centre_pixel_frames(true) >= 20);
}

TEST_CASE("the vectorised Collins update equals the formulas pixel for pixel", "[detect]") {
  // A reference written from ALGORITHMS.md A.1 (with the exposure gain, and the optional limit
  // on the threshold's rise and thin-change test), on an odd width so that both the
  // sixteen-pixel path and the scalar tail run.
  const cv::Size size(103, 7);
  CollinsParams p;
  p.rise_max = GENERATE(0.0, 2.0);
  p.thin_width_px = GENERATE(0.0, 7.0, 9.0, 17.0, 31.0, 35.0);  // 35: without its own path
  // With a wide box of 19 or 25 px in columns 30-79 of rows 0-3, and at the two ends of rows 1
  // and 2 (ParameterMaps::far_ground): runs that end inside a row and at its ends.
  const bool with_wide_box = GENERATE(false, true);
  const int wide_px = GENERATE(19, 25);
  // And with the background's time constant scaled per pixel (1-3x), or not.
  const bool with_time_scale = GENERATE(false, true);
  CAPTURE(p.rise_max, p.thin_width_px, with_wide_box, wide_px, with_time_scale);
  CollinsBackground background(p);
  cv::Mat1f time_scale(size, 1.0f);
  if (with_time_scale) {
    cv::randu(time_scale, 1.0, 3.0);
    background.set_time_scale(value_runs(time_scale, 1.0f));
  }
  cv::Mat1b wide(size, std::uint8_t(0));
  if (with_wide_box) {
    wide(cv::Rect(30, 0, 50, 4)).setTo(255);
    wide(cv::Rect(0, 1, 5, 1)).setTo(255);
    wide(cv::Rect(98, 2, 5, 1)).setTo(255);
    background.set_wide_box(column_runs(wide), wide_px);
  }
  // H, the thin-change test's threshold, is kept in 1/256 of a grey level.
  const auto fixed = [](float grey) { return std::nearbyint(grey * 256.0f) / 256.0f; };
  cv::Mat1f ref_b, ref_t(size, float(p.t0_grey)), ref_h(size, fixed(float(p.t0_grey))), scale(size);
  cv::randu(scale, 0.9, 1.1);
  cv::Mat1b prev, prev2, fg;
  cv::RNG rng(3);
  const auto updated = [&](float t, float d, double rise_max) {
    const double target = std::min(p.c * d, rise_max > 0 ? rise_max * t : 1e30);
    return std::clamp(float(p.alpha * t + (1 - p.alpha) * target), float(p.t_min_grey),
                      float(p.t_max_grey));
  };
  int thin_only = 0;  // pixels found by the thin-change test alone
  int ties = 0;  // pixels within kTieGrey of a threshold that the code and the reference part on
  constexpr float kTieGrey = 0.01f;
  // H is kept in 1/256 grey, and its update is rounded to that each frame: where the code's
  // float arithmetic rounds apart from the reference's (NEON's fused multiply-add on the mast),
  // the two H part by a step now and then, and 95 % of each step stays. Within 4 steps.
  constexpr float kThinTieGrey = 4.0f / 256;
  for (int k = 0; k < 25; ++k) {
    cv::Mat1b frame(size);
    rng.fill(frame, cv::RNG::UNIFORM, 90, 110);
    if (k > 10) frame(cv::Rect(20, 2, 30, 3)) += 25;                   // something appears
    if (k > 12) frame(cv::Rect(70, 1, 2, 5)) += std::uint8_t(k - 12);  // a thin column brightens
    background.apply(frame, scale, fg);
    if (k == 0) {
      frame.convertTo(ref_b, CV_32F);
      prev = frame.clone();
      prev2 = frame.clone();
      continue;
    }
    const float gain = float(cv::mean(frame)[0] / cv::mean(ref_b)[0]);
    for (int v = 0; v < size.height; ++v) {
      std::vector<float> h(std::size_t(size.width), 0.0f);
      if (p.thin_width_px > 0) {
        // h: I - B less its mean over the box's pixels not foreground to the first test, summed
        // in float in the code's order (the centre, then its neighbours from left to right), so
        // that a wide box rounds as the code's does.
        const auto d = [&](int x) { return float(frame(v, x)) - gain * ref_b(v, x); };
        const auto background = [&](int x) { return std::abs(d(x)) <= ref_t(v, x) * scale(v, x); };
        for (int u = 0; u < size.width; ++u) {
          const int radius = wide(v, u) ? wide_px / 2 : int(p.thin_width_px) / 2;
          float sum = background(u) ? d(u) : 0.0f, n = background(u) ? 1.0f : 0.0f;
          for (int x = std::max(0, u - radius); x <= std::min(size.width - 1, u + radius); ++x)
            if (x != u && background(x)) {
              sum += d(x);
              n += 1.0f;
            }
          h[u] = n > 0 ? d(u) - sum / n : 0.0f;
        }
      }
      for (int u = 0; u < size.width; ++u) {
        const float i = frame(v, u), b = gain * ref_b(v, u), t = ref_t(v, u) * scale(v, u);
        const bool moving = std::abs(i - prev(v, u)) > t && std::abs(i - prev2(v, u)) > t;
        bool is_fg = std::abs(i - b) > t;
        bool thin_fg = p.thin_width_px > 0 && std::abs(h[u]) > ref_h(v, u) * scale(v, u);
        // The reference's background agrees with the code's to 1e-3 grey, not to the bit: a pixel
        // that close to a threshold may fall either way, and there the reference follows the
        // code (counted, and few).
        const bool fg_now = fg(v, u) == 255;
        if (fg_now != (is_fg || thin_fg)) {
          INFO("frame " << k << " pixel " << u << "," << v << ": |I - B| " << std::abs(i - b)
                        << " against " << t << ", |h| " << std::abs(h[u]) << " against "
                        << ref_h(v, u) * scale(v, u));
          const bool tie_first = std::abs(std::abs(i - b) - t) < kTieGrey;
          const bool tie_thin = p.thin_width_px > 0 &&
                                std::abs(std::abs(h[u]) - ref_h(v, u) * scale(v, u)) < kThinTieGrey;
          REQUIRE((tie_first || tie_thin));
          (tie_thin ? thin_fg : is_fg) = fg_now;
          REQUIRE(fg_now == (is_fg || thin_fg));
          ++ties;
        }
        thin_only += thin_fg && !is_fg;
        const float rate = is_fg || thin_fg ? float(1 - p.alpha_foreground)
                                            : float((1 - p.alpha) / time_scale(v, u));
        ref_b(v, u) = moving ? b : b + rate * (i - b);
        if (!moving && !is_fg) ref_t(v, u) = updated(ref_t(v, u), std::abs(i - b), p.rise_max);
        if (!moving && !thin_fg)
          ref_h(v, u) = fixed(updated(ref_h(v, u), std::abs(h[u]), p.thin_rise_max));
      }
    }
    prev.copyTo(prev2);
    frame.copyTo(prev);
    CHECK(cv::norm(background.background(), ref_b, cv::NORM_INF) < 1e-3);
  }
  CHECK(cv::countNonZero(fg) > 0);
  if (p.thin_width_px > 0) CHECK(thin_only > 0);
  CHECK(ties <= 3);  // of 17 304 pixel updates
}

TEST_CASE("the distance blur attenuates near horizontal jitter and keeps a rising plume",
          "[detect]") {
  const cv::Size size(200, 120);
  auto maps = flat_maps(size, 1.0);
  // Bottom half near (300 m), top half far (12 km).
  maps.distance_m.rowRange(0, 60).setTo(12000.0f);
  maps.distance_m.rowRange(60, 120).setTo(300.0f);
  AdaptationParams params;
  const ParameterMaps p = build_parameter_maps(maps, size, {}, params, true);
  REQUIRE(p.blur_active);
  CHECK(p.blur_radius_px(100, 100) == 4);  // L = 9 px at the reference (nearest) distance
  CHECK(p.blur_radius_px(10, 100) == 0);   // 9 * 300 / 12000 < 1: no blur far away

  // Near vegetation: 2-px vertical stripes swaying by one pixel.
  auto stripes = [&](int shift) {
    cv::Mat1b img(size, 60);
    for (int u = 0; u < size.width; ++u)
      if (((u + shift) / 2) % 2) img.col(u).setTo(140);
    return img;
  };
  // A plume edge in the near half rising by one row.
  auto plume = [&](int top) {
    cv::Mat1b img(size, 60);
    img(cv::Rect(80, top, 40, 110 - top)).setTo(160);
    return img;
  };
  auto motion_energy = [&](const cv::Mat1b& a, const cv::Mat1b& b, bool blur) {
    cv::Mat1b ba = a, bb = b;
    if (blur) {
      variable_horizontal_box(a, p.blur_radius_px, ba);
      variable_horizontal_box(b, p.blur_radius_px, bb);
    }
    cv::Mat1b diff;
    cv::absdiff(ba, bb, diff);
    return cv::sum(diff.rowRange(60, 120))[0];
  };
  const double sway = motion_energy(stripes(0), stripes(1), false);
  const double sway_blurred = motion_energy(stripes(0), stripes(1), true);
  CHECK(sway_blurred < 0.3 * sway);
  const double rise = motion_energy(plume(70), plume(69), false);
  const double rise_blurred = motion_energy(plume(70), plume(69), true);
  CHECK(rise_blurred > 0.8 * rise);
}

TEST_CASE("the distance blur is as long as a sway of vegetation spans, given the focal length",
          "[detect]") {
  const cv::Size size(100, 20);
  // A preset whose ground starts 1.3 km from the mast (the real tile's p02).
  auto far_preset = flat_maps(size, 1.0, 0.6, 1300, 10000);
  // Without a focal length, A.5's reference (the nearest 5 % of the ground) blurs its nearest
  // ground by the full 9 px ...
  const ParameterMaps by_quantile = build_parameter_maps(far_preset, size, {}, {}, true);
  CHECK(by_quantile.blur_radius_px(10, 0) == 4);
  // ... with f = 1423 px a 0.5-m sway spans 0.5 * 1423 / 1300 = 0.55 px there: no blur at all.
  far_preset.focal_length_px = 1423;
  CHECK_FALSE(build_parameter_maps(far_preset, size, {}, {}, true).blur_active);
  // Ground near the mast: L = round(0.5 * 1423 / D), at most 9 px.
  auto near_preset = flat_maps(size, 1.0, 0.6, 50, 150);
  near_preset.focal_length_px = 1423;
  const ParameterMaps near = build_parameter_maps(near_preset, size, {}, {}, true);
  CHECK(near.blur_radius_px(10, 0) == 4);   // 14 px, clamped to 9
  CHECK(near.blur_radius_px(10, 99) == 2);  // 4.7 -> 5 px at 150 m
  near_preset.focal_length_px = std::nan("");
  CHECK_THROWS_WITH(validate_maps(near_preset, size), Catch::Contains("focal length"));
}

TEST_CASE("variable_horizontal_box is a mean over each pixel's own window", "[detect]") {
  cv::Mat1b in(1, 6);
  in << 0, 10, 20, 30, 40, 50;
  cv::Mat1b radius(1, 6);
  radius << 0, 1, 2, 0, 1, 5;
  cv::Mat1b out;
  variable_horizontal_box(in, radius, out);
  CHECK(out(0, 0) == 0);
  CHECK(out(0, 1) == 10);  // (0 + 10 + 20) / 3
  CHECK(out(0, 2) == 20);  // (0 .. 40) / 5
  CHECK(out(0, 3) == 30);
  CHECK(out(0, 4) == 40);
  CHECK(out(0, 5) == 25);  // clamped window: all six
}

TEST_CASE("wavelet energy falls under a translucent overlay, vanishes under an opaque one",
          "[detect]") {
  const cv::Mat bg = vigil::test::textured_background({128, 128});
  cv::Mat1b luma, chroma;
  ColourScratch scratch;
  luma_and_chroma(bg, luma, chroma, scratch);
  // Fine texture so the Haar bands carry energy.
  cv::Mat1b textured = luma.clone();
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u)
      textured(v, u) = cv::saturate_cast<uchar>(textured(v, u) + ((u + v) % 3) * 12);
  const cv::Rect roi(32, 32, 64, 64);
  cv::Mat1b translucent = textured.clone(), opaque = textured.clone();
  translucent(roi).convertTo(translucent(roi), CV_8U, 0.5, 0.5 * 185);
  opaque(roi).setTo(185);
  const double e_b = wavelet_energy(textured, roi, {});
  const double half = wavelet_energy(translucent, roi, {}) / e_b;
  const double none = wavelet_energy(opaque, roi, {}) / e_b;
  CHECK(half == Approx(0.25).margin(0.03));  // amplitude halved: energy quartered
  CHECK(none < 0.01);
  // Method 1's smoke band (0.15, 0.9) takes the translucent case and not the opaque one.
  CHECK((half > 0.15 && half < 0.9));
  CHECK_FALSE((none > 0.15 && none < 0.9));
  CHECK(wavelet_blocks(roi, {}) == 32 * 32);
}

TEST_CASE("wavelet energy over a mask's interior blocks leaves out the step at its outline",
          "[detect]") {
  // A small translucent patch, 6 x 4 px inside an 8 x 6 box at an odd offset, lighter than the
  // fine-textured land it covers: the blocks its outline crosses hold the step from land to
  // patch, the blocks of its interior (a pixel inside it) only the land's texture seen through it.
  cv::Mat1b land(32, 32);
  for (int v = 0; v < 32; ++v)
    for (int u = 0; u < 32; ++u)
      land(v, u) = cv::saturate_cast<uchar>(60 + ((u + v) % 3) * 12);
  const cv::Rect roi(11, 13, 8, 6);
  cv::Mat1b mask(roi.size(), std::uint8_t(0));
  mask(cv::Rect(1, 1, 6, 4)).setTo(255);
  cv::Mat1b covered = land.clone();
  cv::Mat1b patch = covered(roi);
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u)
      if (mask(v, u)) patch(v, u) = cv::saturate_cast<uchar>(0.5 * patch(v, u) + 0.5 * 200);
  // The box's 4 x 3 blocks all touch the patch; the 2 x 1 in its middle lie a pixel inside its
  // outline, so that no difference the Haar step takes there spans it.
  CHECK(wavelet_blocks(roi, mask) == 12);
  CHECK(wavelet_blocks(roi, mask, WaveletBlocks::interior) == 2);
  // A band two pixels high and aligned with the blocks lies wholly in two of them, but has no
  // interior: a thin far patch (seed 92's clear19, 9 x 2 px) is read over its outline only.
  cv::Mat1b band(roi.size(), std::uint8_t(0));
  band(cv::Rect(2, 2, 4, 2)).setTo(255);
  CHECK(wavelet_blocks(roi, band) == 2);
  CHECK(wavelet_blocks(roi, band, WaveletBlocks::interior) == 0);
  CHECK(wavelet_energy(covered, roi, band, WaveletBlocks::interior) == 0.0);
  const double touching = wavelet_energy(covered, roi, mask) / wavelet_energy(land, roi, mask);
  const double interior = wavelet_energy(covered, roi, mask, WaveletBlocks::interior) /
                          wavelet_energy(land, roi, mask, WaveletBlocks::interior);
  CHECK(touching > 1.8);                         // the outline's step: the texture "rises"
  CHECK(interior == Approx(0.25).margin(0.05));  // amplitude halved inside: energy quartered
  // The same ratio as compare_wavelet_energy() gives in one pass; on a flat background, none.
  const WaveletComparison inside =
      compare_wavelet_energy(covered, land, roi, mask, WaveletBlocks::interior);
  CHECK(inside.blocks == 2);
  const std::optional<double> ratio = inside.ratio(16.0);
  REQUIRE(ratio.has_value());
  CHECK(*ratio == Approx(interior));
  const cv::Mat1b flat(land.size(), std::uint8_t(90));
  CHECK_FALSE(
      compare_wavelet_energy(covered, flat, roi, mask, WaveletBlocks::touching).ratio(16.0));
}

TEST_CASE("chroma saturation falls under grey smoke, convexity tells a disc from a ring",
          "[detect]") {
  const cv::Mat bg = vigil::test::textured_background({64, 64});
  const cv::Mat smoky = vigil::test::with_plume(bg, {32, 32}, 20, 0.6);
  cv::Mat1b y0, c0, y1, c1;
  ColourScratch scratch;
  luma_and_chroma(bg, y0, c0, scratch);
  luma_and_chroma(smoky, y1, c1, scratch);
  REQUIRE(c1.size() == cv::Size(32, 32));  // half resolution
  const cv::Rect centre(13, 13, 6, 6);
  CHECK(cv::mean(c1(centre))[0] < cv::mean(c0(centre))[0] - 5);
  CHECK(y1.size() == cv::Size(64, 64));

  cv::Mat1b disc(41, 41, std::uint8_t(0)), ring(41, 41, std::uint8_t(0));
  cv::circle(disc, {20, 20}, 20, 255, cv::FILLED);
  cv::circle(ring, {20, 20}, 18, 255, 4);
  CHECK(convex_lines(disc) == 10);
  CHECK(convex_lines(ring) < 7);
}

TEST_CASE("the change around a box is read on the ring between its two margins", "[detect]") {
  const cv::Mat1f background(60, 80, 100.0f);
  cv::Mat1b frame(60, 80, std::uint8_t(100));
  const cv::Rect box(30, 20, 10, 10);
  frame(grown_by(box, 8)).setTo(130);  // the ring: +30
  frame(grown_by(box, 2)).setTo(160);  // the box and its inner margin: +60, not read
  CHECK(mean_change_around(frame, background, box, 2, 8) == Approx(30.0));
  // Clipped to the image: a box in the corner reads what lies inside the frame.
  cv::Mat1b corner(60, 80, std::uint8_t(100));
  corner(cv::Rect(0, 0, 20, 20)).setTo(90);
  CHECK(mean_change_around(corner, background, {0, 0, 6, 6}, 2, 8) == Approx(-10.0));
  // Nothing around a box that fills the frame.
  CHECK(mean_change_around(frame, background, {0, 0, 80, 60}, 2, 8) == 0.0);
}

TEST_CASE("the change's coherence: smoke lightens as one, a moved edge both ways", "[detect]") {
  const cv::Mat1f background(40, 40, 100.0f);
  const cv::Rect box(10, 10, 20, 20);
  const cv::Mat1b mask(box.size(), std::uint8_t(255));
  cv::Mat1b frame(40, 40, std::uint8_t(100));
  frame(box).setTo(112);  // every pixel 12 grey lighter
  CHECK(change_coherence(frame, background, box, mask, 0) == Approx(1.0));
  // The left 11 columns 12 grey lighter, the right 9 12 grey darker: a mean of 1.2 over a mean
  // size of 12.
  frame(cv::Rect(21, 10, 9, 20)).setTo(88);
  CHECK(change_coherence(frame, background, box, mask, 0) == Approx(0.1));
  // Read against a ring that dimmed by 20 grey, the same region lightens as one.
  CHECK(change_coherence(frame, background, box, mask, -20) == Approx(1.0));
  // Nothing changed.
  CHECK(change_coherence(cv::Mat1b(40, 40, std::uint8_t(100)), background, box, mask, 0) == 0.0);
}

TEST_CASE("the shift test: a shifted background explains its change, a translucent lift does not",
          "[detect]") {
  // A smooth texture (periods of 19 and 25 px), its value at any real position.
  const auto texture = [](double u, double v) {
    return 120 + 40 * std::sin(u / 3.0) + 30 * std::cos(v / 4.0);
  };
  cv::Mat1f background(60, 80);
  for (int v = 0; v < 60; ++v)
    for (int u = 0; u < 80; ++u)
      background(v, u) = float(texture(u, v));
  const cv::Rect box(30, 20, 16, 12);
  const cv::Mat1b mask(box.size(), std::uint8_t(255));
  const auto frame_of = [&](auto value_at) {
    cv::Mat1b frame(background.size());
    for (int v = 0; v < frame.rows; ++v)
      for (int u = 0; u < frame.cols; ++u)
        frame(v, u) = cv::saturate_cast<std::uint8_t>(value_at(u, v));
    return frame;
  };
  // The scene moved by 0.7 px right and 0.4 px down: all but rounding and the linearisation.
  const cv::Mat1b shifted = frame_of([&](int u, int v) { return texture(u - 0.7, v - 0.4); });
  CHECK(shift_explained_share(shifted, background, box, mask) > 0.9);
  // Smoke: 40 % of a grey of 190 over the same texture. Its change, 0.4 (190 - B), follows the
  // texture's level, not its slope.
  const cv::Mat1b smoke =
      frame_of([&](int u, int v) { return texture(u, v) + 0.4 * (190 - texture(u, v)); });
  CHECK(shift_explained_share(smoke, background, box, mask) < 0.2);
  // No gradient to shift: nothing is explained.
  const cv::Mat1f flat(60, 80, 100.0f);
  CHECK(shift_explained_share(cv::Mat1b(60, 80, std::uint8_t(110)), flat, box, mask) == 0.0);
}

TEST_CASE("candidates: components merge across small gaps, specks are dropped", "[detect]") {
  cv::Mat1b fg(50, 50, std::uint8_t(0));
  fg(cv::Rect(5, 5, 4, 4)).setTo(255);
  fg(cv::Rect(11, 5, 4, 4)).setTo(255);  // 2 px gap: the same plume
  fg(cv::Rect(40, 40, 1, 1)).setTo(255);
  ComponentScratch scratch;
  const auto c = candidates_of(fg, 6, 3, scratch);
  REQUIRE(c.size() == 1);
  CHECK(c[0].bbox == cv::Rect(5, 5, 10, 4));
  CHECK(c[0].pixel_count == 32);
  CHECK(cv::countNonZero(c[0].mask) == 32);
}

TEST_CASE("candidates: a box reached only by the union of two others joins them", "[detect]") {
  // P and Q touch across a corner gap; R is more than the gap from either, but inside the box
  // of the two together, so the merge must go on after P and Q merge. Beside them, S and T are
  // more than the gap apart and stay two candidates. Flipped four ways, so that R comes before
  // and after P and Q in the order the boxes are found.
  cv::Mat1b drawn(60, 80, std::uint8_t(0));
  drawn(cv::Rect(2, 12, 9, 9)).setTo(255);   // P
  drawn(cv::Rect(13, 2, 9, 9)).setTo(255);   // Q: 2 px right of P and 1 px above it
  drawn(cv::Rect(2, 2, 3, 3)).setTo(255);    // R: 8 px left of Q, 7 px above P
  drawn(cv::Rect(40, 40, 4, 4)).setTo(255);  // S
  drawn(cv::Rect(48, 40, 4, 4)).setTo(255);  // T: 4 px right of S, beyond the 3-px gap
  const int flip = GENERATE(2, 0, 1, -1);    // 2: as drawn; else cv::flip's code
  CAPTURE(flip);
  cv::Mat1b fg = drawn.clone();
  if (flip != 2) cv::flip(drawn, fg, flip);
  ComponentScratch scratch;
  auto c = candidates_of(fg, 6, 3, scratch);
  std::sort(c.begin(), c.end(),
            [](const auto& a, const auto& b) { return a.pixel_count > b.pixel_count; });
  REQUIRE(c.size() == 3);
  CHECK(c[0].bbox.size() == cv::Size(20, 19));
  CHECK(c[0].pixel_count == 81 + 81 + 9);
  CHECK(c[1].bbox.size() == cv::Size(4, 4));
  CHECK(c[2].bbox.size() == cv::Size(4, 4));
}

TEST_CASE("with the min-area rule, candidates below the pixel minimum are kept from 30 m^2 on",
          "[detect]") {
  // Left half 10 m^2 per pixel (far land), right half 1 m^2 (near land); no edges of the maps.
  cv::Mat1b fg(40, 80, std::uint8_t(0)), edges(fg.size(), std::uint8_t(0));
  auto maps = vigil::test::flat_maps(fg.size(), 1.0);
  maps.coverage_m2.colRange(0, 40).setTo(10.0f);
  fg(cv::Rect(5, 5, 1, 4)).setTo(255);    // 4 px far: 40 m^2, kept
  fg(cv::Rect(5, 25, 1, 3)).setTo(255);   // 3 px far: 30 m^2, but below the 4-px floor
  fg(cv::Rect(45, 5, 1, 4)).setTo(255);   // 4 px near: 4 m^2, dropped
  fg(cv::Rect(45, 25, 2, 4)).setTo(255);  // 8 px near: the method's own minimum, kept
  ComponentScratch scratch;
  const auto boxes = [&](int floor_px) {
    std::vector<cv::Rect> out;
    for (const auto& c : candidates_by_area(fg, maps, edges, 6, floor_px, 1, scratch))
      out.push_back(c.bbox);
    std::sort(out.begin(), out.end(), [](auto a, auto b) { return a.x + a.y < b.x + b.y; });
    return out;
  };
  CHECK(boxes(4) == std::vector<cv::Rect>{{5, 5, 1, 4}, {45, 25, 2, 4}});
  CHECK(boxes(2) == std::vector<cv::Rect>{{5, 5, 1, 4}, {5, 25, 1, 3}, {45, 25, 2, 4}});
  // The smallest coverage is read on ground pixels only: the sky part of a plume has none.
  maps.coverage_m2(cv::Rect(45, 5, 1, 3)).setTo(0.001f);
  maps.pixel_class(cv::Rect(45, 5, 1, 3)).setTo(1);  // sky
  maps.coverage_m2(8, 45) = 10.0f;
  CHECK(boxes(4) == std::vector<cv::Rect>{{5, 5, 1, 4}, {45, 5, 1, 4}, {45, 25, 2, 4}});
  // All sky, its area unknown: dropped.
  maps.pixel_class(8, 45) = 1;
  CHECK(boxes(4) == std::vector<cv::Rect>{{5, 5, 1, 4}, {45, 25, 2, 4}});
  // A small candidate touching an edge of the maps is dropped; one of the method's own minimum
  // is not.
  edges(7, 5) = 255;
  edges(26, 46) = 255;
  CHECK(boxes(4) == std::vector<cv::Rect>{{45, 25, 2, 4}});
  // With the floor at the minimum, the pixel minimum alone decides.
  edges.setTo(0);
  CHECK(boxes(6) == std::vector<cv::Rect>{{45, 25, 2, 4}});
}

TEST_CASE("the growth rule compares areas at one coverage", "[detect]") {
  // Smoke 1 km away (0.5 m^2 per pixel at its base) in front of land 6 km away (16 m^2 per
  // pixel): when a frame's segmentation misses the base, the same 48 pixels must not read as
  // 32x the area, a burst of 744 m^2 in one second.
  const cv::Size size(64, 64);
  auto maps = flat_maps(size, 16.0);
  maps.coverage_m2(cv::Rect(0, 20, 64, 44)).setTo(0.5f);  // near ground from row 20 down
  Region with_base = rect_region(4, 12, 10);              // rows 10..21: reaches the near ground
  Region without_base = rect_region(4, 12, 4);            // rows 4..15: the far land only
  REQUIRE(measure_region(maps, with_base));
  REQUIRE(measure_region(maps, without_base));
  CHECK(with_base.area_min_m2 == Approx(48 * 0.5));
  CHECK(without_base.area_min_m2 == Approx(48 * 16.0));
  CHECK_FALSE(passes_growth(without_base.area_min_m2, with_base.area_min_m2, 1.0));
  const AreaPair areas = comparable_areas(48, 16.0, 48, 0.5);
  CHECK(areas.now_m2 == Approx(24));
  CHECK(areas.before_m2 == Approx(24));
  CHECK(passes_growth(areas.now_m2, areas.before_m2, 1.0));
  // Real growth is still measured: 1000 px more at 0.5 m^2 in one second is 500 m^2/s.
  const AreaPair burst = comparable_areas(1048, 16.0, 48, 0.5);
  CHECK(burst.now_m2 - burst.before_m2 == Approx(500));
  CHECK_FALSE(passes_growth(burst.now_m2, burst.before_m2, 1.0));
  // Without maps on either side there is no area.
  CHECK(comparable_areas(48, INFINITY, 48, INFINITY).now_m2 == 0);
}

TEST_CASE("a plume rising from a crest is measured at the crest's coverage", "[detect]") {
  // A crest 1.2 km away (0.7 m^2 per pixel, rows 30 and below) in front of land 10 km away
  // (50 m^2 per pixel): the plume's region ends one row above the crest.
  const cv::Size size(64, 64);
  auto maps = flat_maps(size, 50.0);
  maps.coverage_m2(cv::Rect(0, 30, 64, 34)).setTo(0.7f);
  Region plume = rect_region(4, 20, 9);  // rows 9..28
  REQUIRE(measure_region(maps, plume));
  CHECK(plume.area_min_m2 == Approx(80 * 50.0));  // the paper's area: the land behind
  CHECK(plume.foot_coverage_m2 == Approx(0.7));   // 2 rows below the foot: the crest
  // Grown by 20 px in one second: 1000 m^2/s at the land's coverage, 14 m^2/s at the crest's.
  CHECK_FALSE(passes_growth(100 * 50.0, 80 * 50.0, 1.0));
  const AreaPair areas = comparable_areas(100, plume.foot_coverage_m2, 80, plume.foot_coverage_m2);
  CHECK(passes_growth(areas.now_m2, areas.before_m2, 1.0));
  CHECK(growth_coverage(maps, plume, std::nullopt) == Approx(0.7));
  // Three rows above the crest the foot sees the far land only, unless the track's source, the
  // lowest ground point it has had, was on the crest.
  Region higher = rect_region(4, 20, 8);  // rows 8..27
  REQUIRE(measure_region(maps, higher));
  CHECK(higher.foot_coverage_m2 == Approx(50));
  CHECK(growth_coverage(maps, higher, std::nullopt) == Approx(50));
  CHECK(growth_coverage(maps, higher, cv::Point(12, 31)) == Approx(0.7));
  // A source farther than the region's own pixels does not raise its coverage.
  maps.coverage_m2(cv::Rect(0, 0, 64, 5)).setTo(90.0f);
  CHECK(growth_coverage(maps, higher, cv::Point(12, 2)) == Approx(50));
  maps.pixel_class.setTo(pixel_class::sky);
  Region in_sky = rect_region(4, 20, 9);
  CHECK_FALSE(measure_region(maps, in_sky));
  CHECK(std::isinf(in_sky.foot_coverage_m2));
  CHECK(std::isinf(growth_coverage(maps, in_sky, std::nullopt)));
}

TEST_CASE("a plume seen just above a nearer crest is measured at the ground behind it",
          "[detect]") {
  // Land 7 km away (22 m^2 per pixel) above row 30; from row 30 down a ridge 0.8 km away
  // (0.3 m^2 per pixel), whose crest hides the land behind it.
  const cv::Size size(64, 64);
  auto maps = flat_maps(size, 22.0);
  maps.distance_m.setTo(7000.0f);
  maps.distance_m(cv::Rect(0, 30, 64, 34)).setTo(800.0f);
  maps.coverage_m2(cv::Rect(0, 30, 64, 34)).setTo(0.3f);
  const AdaptationParams params;  // the crest's reach: edge_radius_px, 2 px below it
  const ParameterMaps p = build_parameter_maps(maps, size, {}, params, true);
  REQUIRE(p.crest_near_side.size() == 64);
  CHECK(in_runs(p.crest_near_side, {12, 30}));
  CHECK(in_runs(p.crest_near_side, {12, 31}));
  CHECK_FALSE(in_runs(p.crest_near_side, {12, 32}));  // 3 rows below: the ridge's own slope
  CHECK_FALSE(in_runs(p.crest_near_side, {12, 29}));  // the land behind
  // A region of rows 26..31 (two of them the crest's) is smoke behind the crest: 24 px at 22 m^2.
  Region behind = rect_region(4, 6, 26);
  REQUIRE(measure_region(maps, behind, p.crest_near_side));
  CHECK(behind.area_min_m2 == Approx(24 * 22.0));
  // Without the crest map, the paper's conservative area: the crest's coverage, under 30 m^2.
  Region plain = rect_region(4, 6, 26);
  REQUIRE(measure_region(maps, plain));
  CHECK(plain.area_min_m2 == Approx(24 * 0.3));
  // A plume rising from the ridge itself covers its slope farther below the crest: rows 26..33.
  Region in_front = rect_region(4, 8, 26);
  REQUIRE(measure_region(maps, in_front, p.crest_near_side));
  CHECK(in_front.area_min_m2 == Approx(32 * 0.3));
  // A region on the crest's pixels alone has no ground off them: its own smallest coverage.
  Region on_crest = rect_region(4, 2, 30);
  REQUIRE(measure_region(maps, on_crest, p.crest_near_side));
  CHECK(on_crest.area_min_m2 == Approx(8 * 0.3));
  // Method 2's 4-px bins reach 3 px farther past the crest: rows 30..34 are its near side.
  const ParameterMaps binned = build_parameter_maps(maps, size, {}, params, false, 4);
  CHECK(in_runs(binned.crest_near_side, {12, 34}));
  CHECK_FALSE(in_runs(binned.crest_near_side, {12, 35}));
  REQUIRE(measure_region(maps, in_front, binned.crest_near_side));
  CHECK(in_front.area_min_m2 == Approx(32 * 22.0));
  // Without the min-area adaptation there is no crest map.
  AdaptationSwitches no_min_area;
  no_min_area.min_area = false;
  CHECK(build_parameter_maps(maps, size, no_min_area, params, true).crest_near_side.empty());
}

TEST_CASE("the FRI rule reads the risk where the smoke rises", "[detect]") {
  // A shore fire: land with risk 0.6 in rows 30 and below, the lake (risk 0) behind, above.
  const cv::Size size(64, 64);
  auto maps = flat_maps(size, 2.0, 0.6);
  maps.pixel_class(cv::Rect(0, 0, 64, 30)).setTo(3);
  maps.fri(cv::Rect(0, 0, 64, 30)).setTo(0.0f);
  const AdaptationParams params;
  Region plume = rect_region(4, 20, 9);  // rows 9..28: seen against the lake, foot 1 px above land
  REQUIRE(measure_region(maps, plume));
  CHECK(plume.mean_fri == 0);  // the paper's mean: all lake
  CHECK(plume.foot_fri == Approx(0.6));
  CHECK(passes_fri(plume, params));
  // Smoke-like motion on the lake whose foot is on the lake too (glitter) fails.
  Region on_lake = rect_region(4, 10, 5);  // rows 5..14: the shore is 15 rows below
  REQUIRE(measure_region(maps, on_lake));
  CHECK(on_lake.foot_fri == 0);
  CHECK_FALSE(passes_fri(on_lake, params));
  // Only the columns' lowest pixels count: land under a region's upper part does not.
  auto tilted = flat_maps(size, 2.0, 0.0);
  tilted.fri(cv::Rect(0, 0, 64, 20)).setTo(0.6f);  // risky ground far behind, rows 0..19
  Region over_tilt = rect_region(4, 20, 10);       // rows 10..29: the foot on risk-free ground
  REQUIRE(measure_region(tilted, over_tilt));
  CHECK(over_tilt.mean_fri > params.fri_min);
  CHECK_FALSE(passes_fri(over_tilt, params));
}

TEST_CASE("a plume seen against water reads the land its lifted foot rose from, within metres",
          "[detect]") {
  // A crest 1423 m away (1 m per pixel at f = 1423 px) with risk 0.6, rows 40 and below, in
  // front of a lake 10 km away (risk 0) above it.
  const cv::Size size(64, 64);
  auto maps = flat_maps(size, 50.0, 0.0, 10000, 10000);
  maps.focal_length_px = 1423;
  maps.pixel_class(cv::Rect(0, 0, 64, 40)).setTo(pixel_class::water);
  const cv::Rect crest(0, 40, 64, 24);
  maps.pixel_class(crest).setTo(pixel_class::terrain);
  maps.distance_m(crest).setTo(1423.0f);
  maps.coverage_m2(crest).setTo(1.0f);
  maps.fri(crest).setTo(0.6f);
  AdaptationParams params;
  const double lift_max_m = params.water_foot_lift_max_m;
  REQUIRE(lift_max_m == 10);
  // A region 20 rows tall, foot_lift_px rows of water between its lowest row and the crest.
  const auto measured = [&](int foot_lift_px, double max_m, int height_px = 20) {
    Region plume = rect_region(6, height_px, 40 - foot_lift_px - height_px);
    REQUIRE(measure_region(maps, plume, {}, max_m));
    return plume;
  };
  // Its lowest row 9 px above the crest (9 m there, under half its height): the crest's risk,
  // though its foot does not stand on land.
  const Region lifted = measured(8, lift_max_m);
  CHECK(lifted.foot_fri == Approx(0.6));
  CHECK_FALSE(lifted.foot_on_land);
  CHECK(passes_fri(lifted, params));
  // Without the rule, or 12 m above the crest, the water's: none.
  CHECK(measured(8, 0).foot_fri == 0);
  CHECK(measured(11, lift_max_m).foot_fri == 0);
  CHECK_FALSE(passes_fri(measured(11, lift_max_m), params));
  // A region 16 rows tall, lifted by more than half its height, does not stand on the crest.
  CHECK(measured(8, lift_max_m, 18).foot_fri == Approx(0.6));
  CHECK(measured(8, lift_max_m, 16).foot_fri == 0);
  // 9 px above land 5 km away is 32 m: glitter on a lake, not a lifted plume base.
  maps.distance_m(crest).setTo(5000.0f);
  CHECK(measured(8, lift_max_m).foot_fri == 0);
  maps.distance_m(crest).setTo(1423.0f);
  // The reach goes through water only: a strip of sky (beyond the DEM) between ends it.
  maps.pixel_class(cv::Rect(0, 36, 64, 1)).setTo(pixel_class::sky);
  CHECK(measured(8, lift_max_m).foot_fri == 0);
  maps.pixel_class(cv::Rect(0, 36, 64, 1)).setTo(pixel_class::water);
  // A region mostly on land (its upper 12 rows on risk-free land behind the lake) is no plume
  // seen against the water: its foot reads no land below.
  maps.pixel_class(cv::Rect(0, 11, 64, 12)).setTo(pixel_class::terrain);
  const Region mostly_land = measured(9, lift_max_m);  // rows 11..30: 12 on land, 8 on water
  CHECK_FALSE(mostly_land.foot_on_land);
  CHECK(mostly_land.foot_fri == 0);
}

TEST_CASE("the §5 region rules: 30 m^2, mu +- 6 sigma growth, FRI", "[detect]") {
  const cv::Size size(64, 64);
  const auto maps = flat_maps(size, 2.0);  // 2 m^2 per pixel
  Region small = square_region(3);         // 9 px: 18 m^2
  Region large = square_region(5);         // 25 px: 50 m^2
  REQUIRE(measure_region(maps, small));
  REQUIRE(measure_region(maps, large));
  CHECK(small.area_min_m2 == Approx(18));
  CHECK_FALSE(passes_min_area(small));
  CHECK(large.area_sum_m2 == Approx(50));
  CHECK(passes_min_area(large));
  // A 20 m^2 region (10 px) fails and a 40 m^2 one (20 px) passes at the same pixel size.
  Region twenty = rect_region(5, 2), forty = rect_region(5, 4);
  REQUIRE(measure_region(maps, twenty));
  REQUIRE(measure_region(maps, forty));
  CHECK(twenty.area_min_m2 == Approx(20));
  CHECK_FALSE(passes_min_area(twenty));
  CHECK(passes_min_area(forty));
  // Of a track whose regions have measured 40 m^2, the 20 m^2 region passes; of one whose
  // largest was 25 m^2 it does not.
  CHECK(passes_min_area(twenty, forty.area_min_m2));
  CHECK_FALSE(passes_min_area(twenty, 25.0));

  CHECK(passes_growth(160.4, 0, 10));        // 16.04 m^2/s, the mean
  CHECK(passes_growth(4740, 0, 10));         // 474 m^2/s: just inside mu + 6 sigma
  CHECK_FALSE(passes_growth(10000, 0, 10));  // 1000 m^2/s
  CHECK_FALSE(passes_growth(0, 5000, 10));   // collapsing by 500 m^2/s

  AdaptationParams params;
  CHECK(passes_fri(large, params));  // 0.6
  auto water = flat_maps(size, 2.0, 0.0);
  water.pixel_class.setTo(3);
  Region over_water = square_region(5);
  REQUIRE(measure_region(water, over_water));
  CHECK(over_water.mean_fri == 0);
  CHECK(over_water.foot_fri == 0);
  CHECK_FALSE(passes_fri(over_water, params));
  // The ground point is the region's lowest pixel; all-sky regions have none.
  CHECK(large.lat_deg.value() == 45.0);
  CHECK(large.distance_median_m > 1000);
  auto sky = flat_maps(size, 2.0);
  sky.pixel_class.setTo(1);
  Region in_sky = square_region(5);
  CHECK_FALSE(measure_region(sky, in_sky));
}

TEST_CASE("maps with NaN or negative coverage, or of the wrong size, are rejected", "[detect]") {
  const cv::Size size(40, 30);
  auto maps = flat_maps(size, 2.0);
  CHECK_NOTHROW(validate_maps(maps, size));
  CHECK_THAT(vigil::test::message_of<std::invalid_argument>([&] {
               validate_maps(maps, {41, 30});
             }),
             Catch::Contains("40x30") && Catch::Contains("41x30"));
  auto nan = maps;
  nan.coverage_m2 = maps.coverage_m2.clone();
  nan.coverage_m2(5, 7) = NAN;
  CHECK_THAT(vigil::test::message_of<std::invalid_argument>([&] { validate_maps(nan, size); }),
             Catch::Contains("coverage") && Catch::Contains("(7,5)"));
  auto negative = maps;
  negative.coverage_m2 = maps.coverage_m2.clone();
  negative.pixel_class = maps.pixel_class.clone();
  negative.pixel_class(2, 3) = 1;  // sky may have no coverage, but not a negative one
  negative.coverage_m2(2, 3) = -1;
  CHECK_THAT(vigil::test::message_of<std::invalid_argument>([&] { validate_maps(negative, size); }),
             Catch::Contains("negative coverage"));
  auto sky_nan = maps;
  sky_nan.pixel_class = maps.pixel_class.clone();
  sky_nan.coverage_m2 = maps.coverage_m2.clone();
  sky_nan.pixel_class(2, 3) = 1;
  sky_nan.coverage_m2(2, 3) = NAN;
  CHECK_NOTHROW(validate_maps(sky_nan, size));
}

TEST_CASE("the 16-bit running mean follows the float one within 1/256 grey", "[detect]") {
  cv::RNG rng(9);
  cv::Mat1w mean;
  cv::Mat1f reference;
  for (const double weight_new : {0.3, 0.05, 0.9}) {
    CAPTURE(weight_new);
    mean.release();
    for (int k = 0; k < 200; ++k) {
      cv::Mat1b frame(9, 37);
      rng.fill(frame, cv::RNG::UNIFORM, 0, 256);  // the whole range, to test for overflow
      running_mean_q8(frame, weight_new, mean);
      if (k == 0)
        frame.convertTo(reference, CV_32F);
      else
        cv::accumulateWeighted(frame, reference, weight_new);
      cv::Mat1f got;
      mean.convertTo(got, CV_32F, 1.0 / 256);
      // Each update rounds to 1/256 grey; the errors decay as the mean forgets.
      REQUIRE(cv::norm(got, reference, cv::NORM_INF) <= 1.0 / 256 / weight_new + 1e-3);
    }
  }
  // A weight of 1 (no mean) is the frame itself.
  const cv::Mat1b frame(4, 4, std::uint8_t(77));
  running_mean_q8(frame, 1.0, mean);
  CHECK(mean(2, 2) == 77 * 256);
}
