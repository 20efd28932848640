// The three methods end to end on frames built in code: what each must find and must not.
#include <catch2/catch.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <tuple>

#include "expect_error.hpp"
#include "scenes.hpp"
#include "vigil/detect/methods.hpp"

using namespace vigil::detect;
using vigil::test::flat_maps;

namespace {

const cv::Size kSize(320, 240);
const int kBaseRow = 160;
const cv::Point kSource(160, 145);  // inside the plume from its first frame on

// A plume appearing at t = 10 s with a radius of 8 px, growing by 0.5 px per second at 1 fps,
// upwards: its base stays on row 160, as smoke rises from a fixed source.
cv::Mat plume_frame(const cv::Mat& bg, int k, double opacity) {
  cv::Mat frame = bg;
  const int radius = 8 + (k - 10) / 2;
  if (k >= 10) frame = vigil::test::with_plume(bg, {kSource.x, kBaseRow - radius}, radius, opacity);
  return vigil::test::with_noise(frame, k);
}

struct Outcome {
  int first_alarm_frame = -1;
  int alarm_frames = 0;
  bool alarm_on_plume = false;  // an alarm region contains the source
};

Outcome run(Detector& detector, int frames, double opacity, bool plume = true,
            double first_t_s = 0) {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  Outcome o;
  for (int k = 0; k < frames; ++k) {
    const cv::Mat frame = plume ? plume_frame(bg, k, opacity) : vigil::test::with_noise(bg, k);
    const FrameResult r = detector.process(frame, first_t_s + k);
    bool alarm = false;
    for (const auto& region : r.regions)
      if (region.alarm) {
        alarm = true;
        if (region.bbox.contains(kSource)) o.alarm_on_plume = true;
      }
    if (alarm && o.first_alarm_frame < 0) o.first_alarm_frame = k;
    o.alarm_frames += alarm;
  }
  return o;
}

std::unique_ptr<Detector> make(Method m, Variant v, const SceneMaps& maps = {},
                               AdaptationSwitches on = {},
                               const std::map<std::string, double>& overrides = {}) {
  DetectorConfig c;
  c.method = m;
  c.variant = v;
  c.adaptations = on;
  c.overrides = overrides;
  return make_detector(c, maps);
}

// A standard detector of `method` with base parameters overridden by name.
std::unique_ptr<Detector> standard_with(Method method,
                                        const std::map<std::string, double>& overrides) {
  return make(method, Variant::standard, {}, {}, overrides);
}

// Alarm regions of Method 3 standard, parameters overridden by name, summed over `frames`
// frames of a scene (frame_at(k) is frame k, at k seconds).
int method3_alarms(const std::map<std::string, double>& overrides, int frames,
                   const std::function<cv::Mat(int)>& frame_at) {
  auto d = standard_with(Method::m3, overrides);
  int alarms = 0;
  for (int k = 0; k < frames; ++k)
    for (const auto& r : d->process(frame_at(k), k).regions)
      alarms += r.alarm;
  return alarms;
}

// Alarm regions of Method 3 adaptive on `maps`, one parameter overridden, summed over 40 frames
// of a scene (frame_at(k) is frame k, at k seconds).
int method3_adaptive_alarms(const SceneMaps& maps, const std::string& parameter, double value,
                            cv::Mat (*frame_at)(int)) {
  auto d = make(Method::m3, Variant::adaptive, maps, {}, {{parameter, value}});
  int alarms = 0;
  for (int k = 0; k < 40; ++k)
    for (const auto& r : d->process(frame_at(k), k).regions)
      alarms += r.alarm;
  return alarms;
}

// Maps of a lake shore: risk-free water above row kBaseRow, land from it down.
SceneMaps shore_maps() {
  auto shore = flat_maps(kSize, 2.0);
  shore.pixel_class(cv::Rect(0, 0, kSize.width, kBaseRow)).setTo(3);
  shore.fri(cv::Rect(0, 0, kSize.width, kBaseRow)).setTo(0.0f);
  return shore;
}

// Terrain seen through haze: the test texture blended towards a haze colour.
cv::Mat hazy_background(double texture_weight, cv::Scalar haze) {
  cv::Mat bg;
  cv::addWeighted(vigil::test::textured_background(kSize), texture_weight,
                  cv::Mat(kSize, CV_8UC3, haze), 1 - texture_weight, 0, bg);
  return bg;
}

struct PlumeScene {
  cv::Mat background;
  int frames = 40;
  double opacity = 0.5;  // 0: no plume, a static scene
  double grey = 185;
  double noise_sigma = 1.5;
};

struct AlarmCount {
  int on_source = 0;  // alarm regions that contain the plume's source, summed over frames
  int anywhere = 0;
};

// A standard detector of `method`, one parameter overridden, on the test plume (from frame 10,
// growing upwards from row kBaseRow) over the scene's background.
AlarmCount standard_alarms(Method method, const std::map<std::string, double>& overrides,
                           const PlumeScene& scene) {
  auto d = standard_with(method, overrides);
  AlarmCount n;
  for (int k = 0; k < scene.frames; ++k) {
    const int radius = 8 + std::max(k - 10, 0) / 2;
    cv::Mat frame = scene.background;
    if (scene.opacity > 0 && k >= 10)
      frame = vigil::test::with_plume(scene.background, {kSource.x, kBaseRow - radius}, radius,
                                      scene.opacity, scene.grey);
    for (const auto& r :
         d->process(vigil::test::with_noise(frame, k, scene.noise_sigma), k).regions) {
      n.on_source += r.alarm && r.bbox.contains(kSource);
      n.anywhere += r.alarm;
    }
  }
  return n;
}

AlarmCount standard_alarms(Method method, const std::string& parameter, double value,
                           const PlumeScene& scene) {
  return standard_alarms(method, {{parameter, value}}, scene);
}

// The edge of a lasting change (left by a passing shadow): a crisp, noise-free patch that appears
// at frame 10, grows for 6 s and then stays exactly as it is.
cv::Mat still_patch_frame(const cv::Mat& bg, int k) {
  cv::Mat frame = bg.clone();
  const int grown = std::clamp(k - 10, 0, 6);
  if (k >= 10)
    frame(cv::Rect(150, kBaseRow - 6 - grown, 14 + grown, 6 + grown))
        .setTo(cv::Scalar(175, 180, 180));
  return frame;
}

// Flat ground distance_m away whose pixels cover (distance_m / 1000 m)^2 each, as through a
// 1000-px lens, with the focal length the maps give (0: none).
SceneMaps ground_through_lens(double distance_m, double focal_length_px) {
  SceneMaps maps = flat_maps(kSize, std::pow(distance_m / 1000, 2), 0.6, distance_m, distance_m);
  maps.focal_length_px = focal_length_px;
  return maps;
}

// A translucent patch (half grey 185) that appears at frame 10, grows for 10 s and then holds to
// the pixel.
cv::Mat still_veil_frame(const cv::Mat& bg, int k) {
  cv::Mat frame = bg.clone();
  const int grown = std::clamp(k - 10, 0, 10);
  if (k >= 10) {
    const cv::Rect box(150, kBaseRow - 12 - grown, 16 + grown, 12 + grown);
    cv::addWeighted(bg(box), 0.5, cv::Mat(box.size(), CV_8UC3, cv::Scalar::all(185)), 0.5, 0,
                    frame(box));
  }
  return frame;
}

// A detector's first alarm frame over `frames` frames of a scene on the test background (-1:
// none), and its alarm regions from frame `from` on.
struct AlarmTimes {
  int first_alarm_frame = -1;
  int late_alarms = 0;
};
AlarmTimes alarm_times(Detector& detector, int frames, int from,
                       cv::Mat (*frame_at)(const cv::Mat&, int)) {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  AlarmTimes times;
  for (int k = 0; k < frames; ++k)
    for (const auto& r : detector.process(frame_at(bg, k), k).regions) {
      if (r.alarm && times.first_alarm_frame < 0) times.first_alarm_frame = k;
      times.late_alarms += r.alarm && k >= from;
    }
  return times;
}

// The same patch, grown, then flipping: every third frame its top 3 rows are gone, so it never
// holds still three frames in a row (seed 2's clear19: a 4.6-km patch flipping between 10 and
// 7 px).
cv::Mat flipping_patch_frame(const cv::Mat& bg, int k) {
  if (k < 16 || k % 3 != 1) return still_patch_frame(bg, k);
  cv::Mat frame = bg.clone();
  frame(cv::Rect(150, kBaseRow - 9, 20, 9)).setTo(cv::Scalar(175, 180, 180));
  return frame;
}

// Alarm frames of Method 3 standard, one parameter overridden, over 40 frames of a patch scene.
// The young span is off: growing in every step for 6 s with its top rising, the patch is a young
// plume to it (the test "... before its track is 8 s old" shows what that costs); these tests
// are of the rules that judge what the 8-s span sees. The running mean of the input is 0.5: at
// the default 0.7 the flipping patch raises no alarm with the flip rule off either, and the test
// would not show what the rule does.
int method3_patch_alarms(cv::Mat (*frame_at)(const cv::Mat&, int), const std::string& parameter,
                         double value) {
  std::map<std::string, double> overrides{{"young_span_s", 0}, {"input_alpha", 0.5}};
  overrides[parameter] = value;
  const cv::Mat bg = vigil::test::textured_background(kSize);
  return method3_alarms(overrides, 40, [&](int k) { return frame_at(bg, k); });
}

}  // namespace

TEST_CASE("Method 1 finds a slowly growing translucent plume and nothing in a static scene",
          "[detect][m1]") {
  auto d = make(Method::m1, Variant::standard);
  const Outcome o = run(*d, 40, 0.5);
  CHECK(o.alarm_on_plume);
  CHECK(o.first_alarm_frame >= 10);
  CHECK(o.first_alarm_frame <= 20);
  auto quiet = make(Method::m1, Variant::standard);
  CHECK(run(*quiet, 40, 0.5, false).alarm_frames == 0);
  CHECK(d->name() == "m1-standard");
}

TEST_CASE("Method 1's boundary flicker counts at 10 fps and not at 1 fps", "[detect][m1]") {
  // A plume whose edge wavers by 2 px from frame to frame.
  const cv::Mat bg = vigil::test::textured_background(kSize);
  auto flicker_seen = [&](double fps) {
    auto d = make(Method::m1, Variant::standard);
    bool seen = false;
    for (int k = 0; k < 60; ++k) {
      const int radius = k < 10 ? 0 : 12 + (k % 2) * 2;
      cv::Mat frame = radius ? vigil::test::with_plume(bg, {160, 140}, radius, 0.5) : bg;
      for (const auto& r : d->process(vigil::test::with_noise(frame, k), k / fps).regions)
        seen = seen || (r.stages_passed & stage::flicker);
    }
    return seen;
  };
  CHECK(flicker_seen(10.0));
  CHECK_FALSE(flicker_seen(1.0));
}

TEST_CASE("Method 3 finds the plume on land and nothing in a static scene", "[detect][m3]") {
  auto d = make(Method::m3, Variant::standard);
  const Outcome o = run(*d, 40, 0.65);
  CHECK(o.alarm_on_plume);
  CHECK(o.first_alarm_frame >= 10);
  auto quiet = make(Method::m3, Variant::standard);
  CHECK(run(*quiet, 40, 0.65, false).alarm_frames == 0);
  // Over water (the maps' context) the same plume is never an alarm.
  auto water = flat_maps(kSize, 2.0);
  water.pixel_class.setTo(3);
  auto on_water = make(Method::m3, Variant::adaptive, water);
  CHECK(run(*on_water, 40, 0.65).alarm_frames == 0);
  // A shore fire: the plume rises from land on row 160 and is seen against the lake behind it.
  const SceneMaps shore = shore_maps();
  auto on_shore = make(Method::m3, Variant::adaptive, shore);
  CHECK(run(*on_shore, 40, 0.65).alarm_on_plume);
  // The context rule alone: the plume also passes when the land begins within 3 px below its
  // foot (its faint base is seldom segmented down to the shore) ... With the running mean at
  // 0.5: at the default 0.7 this fast-growing test plume does not pass on the context rule alone
  // at either offset (the whole adaptive variant above does), and the offsets show the gap at 0.5.
  AdaptationSwitches context_only = AdaptationSwitches::none();
  const std::map<std::string, double> quick_mean{{"input_alpha", 0.5}};
  auto near_shore = flat_maps(kSize, 2.0);
  near_shore.pixel_class(cv::Rect(0, 0, kSize.width, kBaseRow + 5)).setTo(3);
  auto above_shore = make(Method::m3, Variant::adaptive, near_shore, context_only, quick_mean);
  CHECK(run(*above_shore, 40, 0.65).alarm_on_plume);
  // ... but not when the land begins farther below it: glitter along a shore is not smoke.
  auto off_shore = flat_maps(kSize, 2.0);
  off_shore.pixel_class(cv::Rect(0, 0, kSize.width, kBaseRow + 8)).setTo(3);
  auto on_water_near_shore =
      make(Method::m3, Variant::adaptive, off_shore, context_only, quick_mean);
  CHECK(run(*on_water_near_shore, 40, 0.65).alarm_frames == 0);
}

TEST_CASE(
    "Method 3 standard: a plume in what looks like sky must stand within silhouette_gap_px of land",
    "[detect][m3]") {
  // Hazy land that the image's segmentation takes for sky (bluish) down to row kBaseRow + gap,
  // clear land below: a far plume's faint base, seen against the haze, ends above the land.
  const auto alarms_on_plume = [](int gap_px, double silhouette_gap_px) {
    cv::Mat bg = vigil::test::textured_background(kSize);
    const cv::Rect haze(0, 0, kSize.width, kBaseRow + gap_px);
    cv::addWeighted(bg(haze), 0.25, cv::Mat(haze.size(), CV_8UC3, cv::Scalar(230, 190, 160)), 0.75,
                    0, bg(haze));
    PlumeScene scene;
    scene.background = bg;
    scene.opacity = 0.65;
    return standard_alarms(Method::m3, "silhouette_gap_px", silhouette_gap_px, scene).on_source;
  };
  CHECK(alarms_on_plume(0, 3) > 0);    // on the land line: found at any gap
  CHECK(alarms_on_plume(12, 3) == 0);  // 12 px above it: not at 3 px ...
  CHECK(alarms_on_plume(12, 24) > 0);  // ... and at 24, the default
}

TEST_CASE("Method 3: a growing patch that drifts sideways, as a cloud shadow does, is no alarm",
          "[detect][m3]") {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const auto alarms = [&](double young_box_slack_px) {
    auto d = standard_with(Method::m3, {{"young_box_slack_px", young_box_slack_px}});
    int n = 0;
    for (int k = 0; k < 40; ++k) {
      cv::Mat frame = bg;
      const int radius = 10 + (k - 10) / 2;  // grows, and its base stays on row 170
      if (k >= 10)
        frame = vigil::test::with_plume(bg, {40 + 6 * (k - 10), 170 - radius}, radius, 0.65);
      for (const auto& r : d->process(vigil::test::with_noise(frame, k), k).regions)
        n += r.alarm;
    }
    return n;
  };
  CHECK(alarms(0) == 0);  // the default
  // Its region grows in every step with its trail, top rising: only the young track's box that
  // must hold its box of 2 s before keeps it from passing early. Over 2 s the trail's left
  // edge moves by 1 px, and a slack of 1 px lets it pass.
  CHECK(alarms(1) > 0);
  CHECK(alarms(1000) > 0);
}

// The first frame a Method 3 standard detector alarms on a plume rising from kSource whose
// radius is radius_at(k) px from frame 10 on (-1: never), and the first frame a region on it
// was seen, alarm or not.
struct FirstAlarm {
  int alarm = -1, seen = -1;
};
FirstAlarm first_alarm_on_plume(const std::map<std::string, double>& overrides,
                                int (*radius_at)(int)) {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  auto d = standard_with(Method::m3, overrides);
  FirstAlarm first;
  for (int k = 0; k < 40; ++k) {
    cv::Mat frame = bg;
    const int radius = radius_at(k);
    if (k >= 10) frame = vigil::test::with_plume(bg, {kSource.x, kBaseRow - radius}, radius, 0.65);
    for (const auto& r : d->process(vigil::test::with_noise(frame, k), k).regions) {
      if (!r.bbox.contains(kSource)) continue;
      if (first.seen < 0) first.seen = k;
      if (r.alarm) {
        first.alarm = k;
        return first;
      }
    }
  }
  return first;
}

TEST_CASE("Method 3: a plume growing in place in every step is alarmed before its track is 8 s old",
          "[detect][m3]") {
  const auto every_second = [](int k) { return 8 + std::max(k - 10, 0); };  // 1 px/s, upwards
  const auto first_alarm = [&](double young_span_s, double young_steps) {
    return first_alarm_on_plume(
        {{"young_span_s", young_span_s}, {"young_steps", young_steps}, {"confirm_frames", 2}},
        every_second);
  };
  const FirstAlarm without = first_alarm(0, 3), young = first_alarm(2, 3), four = first_alarm(3, 4);
  CAPTURE(young.alarm, young.seen, four.alarm, four.seen, without.alarm);
  REQUIRE(young.alarm >= 10);
  REQUIRE(young.seen >= 10);
  REQUIRE(four.seen == young.seen);
  REQUIRE(without.alarm >= 10);
  // With the young path (the default: 3 observations over 2 s) the dynamics pass on the
  // track's 3rd observation, this frame's included, and the 2nd confirming frame raises the
  // alarm on the 4th: 3 frames after the region is first seen.
  CHECK(young.alarm - young.seen == 3);
  // Reading 4 observations over 3 s (until the twenty-sixth pass), a frame later.
  CHECK(four.alarm - four.seen == 4);
  // Without it the track must be 8 s old first.
  CHECK(without.alarm >= 10 + 9);
  // The cost: a lasting change's edge that grows in place in every step for 6 s, top rising,
  // passes as one too, and the standard variant keeps the alarm once the patch holds still.
  CHECK(method3_patch_alarms(still_patch_frame, "young_span_s", 2) > 0);
}

TEST_CASE("Method 3 adaptive: on water the young path reads dynamics_steps observations",
          "[detect][m3]") {
  // The plume of the shore test above ("Method 3 finds the plume on land ..."): rising from
  // land on row kBaseRow and seen against the lake behind it, its region's context is water.
  auto land = flat_maps(kSize, 2.0);
  const SceneMaps shore = shore_maps();
  const auto first_alarm = [&](const SceneMaps& maps, double young_steps) {
    auto d = make(Method::m3, Variant::adaptive, maps, {}, {{"young_steps", young_steps}});
    return run(*d, 40, 0.65).first_alarm_frame;
  };
  const int on_land = first_alarm(land, 3), on_shore = first_alarm(shore, 3);
  CAPTURE(on_land, on_shore);
  REQUIRE(on_land >= 10);
  // On land the young path passes on 3 observations; on water it waits for a 4th, as glitter
  // next to a shore grows for two steps as often as a plume does.
  CHECK(on_shore == on_land + 1);
  // Reading as many observations on land (young_steps 4), the two are alarmed together.
  CHECK(first_alarm(shore, 4) == first_alarm(land, 4));
}

TEST_CASE("Method 3: young_grown_min sets how many of the young span's steps must add pixels",
          "[detect][m3]") {
  // The same plume, but every third second its edge pulls back by a pixel (and then grows by 3):
  // of any 3 steps, 2 add pixels.
  const auto stalling = [](int k) {
    const int grown_s = std::max(k - 10, 0);
    return 8 + grown_s - (grown_s % 3 == 2 ? 2 : 0);
  };
  // Over 4 observations (3 steps) and 3 s, as until the twenty-sixth pass: of any 2 steps, one
  // may pull back, and at the default of 3 observations the test would not show the rule.
  const auto first_alarm = [&](double young_grown_min) {
    return first_alarm_on_plume({{"young_grown_min", young_grown_min},
                                 {"young_steps", 4},
                                 {"young_span_s", 3},
                                 {"confirm_frames", 2}},
                                stalling);
  };
  const FirstAlarm every_step = first_alarm(3), two_of_three = first_alarm(2);
  CAPTURE(every_step.alarm, every_step.seen, two_of_three.alarm, two_of_three.seen);
  REQUIRE(every_step.seen >= 10);
  REQUIRE(two_of_three.alarm >= 10);
  // At the default every step must add pixels: the young path never passes, and the alarm
  // waits for the 8-s span. At 2 the young path passes, and the alarm comes as on the plume of
  // the test above that grows in every step read over 4 observations, 4 frames after the region
  // is first seen.
  CHECK(every_step.alarm >= every_step.seen + 8);
  CHECK(two_of_three.alarm - two_of_three.seen == 4);
}

TEST_CASE("Methods 1 and 3: a patch that darkens the land, as a cloud shadow does, is no alarm",
          "[detect][m1][m3]") {
  // Hazy, light grey-green terrain (far land), and a patch that grows and rises in place like
  // the test plume, grey enough for the colour models either way: blended towards grey 205 it
  // lightens the land as smoke does, towards grey 100 it darkens it as a shadow does.
  const cv::Mat bg = hazy_background(0.3, cv::Scalar(150, 160, 150));
  const auto alarms = [&](Method method, double grey, double lift_min) {
    PlumeScene scene{bg};
    scene.grey = grey;
    std::map<std::string, double> overrides{{"lift_min", lift_min}};
    // Method 3's coherence test refuses the darkening too (the rule off: at 0).
    if (method == Method::m3 && lift_min < 0) overrides["lift_coherence_min"] = 0;
    return standard_alarms(method, overrides, scene).on_source;
  };
  for (const Method method : {Method::m1, Method::m3}) {
    CAPTURE(to_string(method));
    CHECK(alarms(method, 205, 0) > 0);
    CHECK(alarms(method, 100, 0) == 0);
    CHECK(alarms(method, 100, -1000) > 0);  // the rule off: the shadow passes every other clue
  }
}

TEST_CASE("Method 3 adaptive: a region mostly in the sky must lighten the land it covers",
          "[detect][m3][adaptive]") {
  // The maps' sky above row 145, land below; in the frames a bright sky (209 grey) over hazy
  // land. The test plume (base on row 160, growing upwards) soon has most of its pixels in the
  // sky, where grey smoke may be darker than the sky and the lift test does not apply; its lower
  // rows lie on the land. Blended towards grey 205 it lightens the land as smoke does; towards
  // grey 100 it darkens it, as a cloud's shadow does under the cloud that moves in above it
  // (seed 51's clear17).
  constexpr int kSkyline = 145;
  SceneMaps maps = flat_maps(kSize, 2.0);
  maps.pixel_class.rowRange(0, kSkyline).setTo(pixel_class::sky);
  maps.coverage_m2.rowRange(0, kSkyline).setTo(NAN);
  maps.distance_m.rowRange(0, kSkyline).setTo(NAN);
  maps.fri.rowRange(0, kSkyline).setTo(NAN);
  const auto scene = [](double land_texture, cv::Scalar haze) {
    cv::Mat bg = hazy_background(land_texture, haze);
    bg.rowRange(0, kSkyline).setTo(cv::Scalar(215, 210, 205));
    return bg;
  };
  const auto alarms = [&](const cv::Mat& bg, double grey, double share) {
    auto d = make(Method::m3, Variant::adaptive, maps, {}, {{"sky_land_lift_share", share}});
    int on_source = 0;
    for (int k = 0; k < 40; ++k) {
      const int radius = 8 + std::max(k - 10, 0) / 2;
      cv::Mat frame = bg;
      if (k >= 10)
        frame = vigil::test::with_plume(bg, {kSource.x, kBaseRow - radius}, radius, 0.5, grey);
      for (const auto& r : d->process(vigil::test::with_noise(frame, k), k).regions)
        on_source += r.alarm && r.bbox.contains(kSource);
    }
    return on_source;
  };
  const cv::Mat land = scene(0.3, cv::Scalar(150, 160, 150));  // 50-60 grey below the sky
  CHECK(alarms(land, 205, 0.25) > 0);
  CHECK(alarms(land, 100, 0.25) == 0);
  CHECK(alarms(land, 100, 0) > 0);  // the rule off: the darkening passes as a sky region
  // Far land lost in haze, 10 grey below the sky: smoke in front of it may be darker than it,
  // as in front of the sky (seed 10's smoke06).
  const cv::Mat hazed = scene(0.1, cv::Scalar(212, 212, 212));
  CHECK(alarms(hazed, 100, 0.25) > 0);
}

TEST_CASE("Method 3: a young plume over green land keeps its tint and passes the colour model",
          "[detect][m3]") {
  // The test terrain is green (|G - B| 60 grey, +-20), and the plume blends it 40 % of the way to
  // grey: its pixels keep |G - B| 24-48, as a young plume of the suite over green land does
  // (25-38), with HSI saturation about 0.13, well below the model's 0.25.
  PlumeScene scene{vigil::test::textured_background(kSize)};
  scene.opacity = 0.4;
  const auto alarms = [&](double spread) {
    return standard_alarms(Method::m3, "channel_spread_max", spread, scene).on_source;
  };
  CHECK(alarms(25) == 0);  // A.3's spread: the tint fails the colour clue, and with it the alarm
  CHECK(alarms(30) > 0);   // the default
}

TEST_CASE("Method 3: a patch that grows, then holds still to the pixel, loses its alarm at once",
          "[detect][m3]") {
  // still_patch_frame: smoke never holds still to the pixel. The patch passes the dynamics on
  // the frame its 8 s are up, one frame before its outline has held for 3 observations; the
  // alarm raised there (1 confirming frame) is withdrawn on the next (Verdict::withdraw).
  const auto run_patch = [](double frozen_steps) {
    return method3_patch_alarms(still_patch_frame, "frozen_steps", frozen_steps);
  };
  CHECK(run_patch(3) == 1);
  CHECK(run_patch(0) > 10);  // the rule off: the per-frame clues keep the alarm
}

TEST_CASE("Method 3: a patch that flips between two outlines loses its alarm at once",
          "[detect][m3]") {
  // Read as growth every third frame, it passes the dynamics unless a return to an outline seen
  // in the last steps fails them (Track::returned), and is withdrawn when it returns on the
  // frame after its alarm was raised.
  const auto run_patch = [](double reject_returns) {
    return method3_patch_alarms(flipping_patch_frame, "reject_returns", reject_returns);
  };
  CHECK(run_patch(1) == 1);
  CHECK(run_patch(0) > 10);  // the rule off: the flips pass the dynamics, frozen rule or not
}

TEST_CASE("adaptive variants: a region that holds still longer than smoke can loses its alarm",
          "[detect][adaptive]") {
  // The patch above, distance_m away through a 1000-px lens (distance_m / 1000 m per pixel): smoke
  // at 0.5 m/s moves its outline by `cells` px within cells x distance_m / 1000 / 0.5 s. With the
  // frozen-region rule off, the dynamics raise the alarm once the patch has grown; then it holds
  // still to the pixel from frame 16 on. (Without the thin-change test, whose pixels at the crisp
  // patch's rim come and go for a few frames more and so delay the release.) Returns the alarm
  // frames from frame `from` on, of `frames`.
  const auto alarms_from = [](double focal_length_px, double distance_m, double cells, int from,
                              int frames) {
    const SceneMaps maps = ground_through_lens(distance_m, focal_length_px);
    DetectorConfig c;
    c.method = Method::m3;
    c.variant = Variant::adaptive;
    c.overrides["frozen_steps"] = 0;
    c.overrides["thin_width_px"] = 0;
    c.adaptation_params.still_outline_cells = cells;
    auto d = make_detector(c, maps);
    const AlarmTimes times = alarm_times(*d, frames, from, still_patch_frame);
    CHECK(times.first_alarm_frame >= 10);
    return times.late_alarms;
  };
  // 1 km, 8 px: released 16 s after it froze, from frame 32 on.
  CHECK(alarms_from(1000, 1000, 8, 34, 60) == 0);
  CHECK(alarms_from(0, 1000, 8, 34, 60) >= 20);  // without a focal length the rule cannot judge
  // 2.5 km, 8 px: 40 s, longer than the observations a track keeps (Track::kHistory): the alarm
  // stands until frame 56, then goes (without a focal length it stands until frame 65, when the
  // background has learnt the crisp patch and its clues fail).
  CHECK(alarms_from(1000, 2500, 8, 34, 56) == 22);
  CHECK(alarms_from(1000, 2500, 8, 56, 66) == 0);
  CHECK(alarms_from(0, 2500, 8, 56, 66) >= 8);
  // At 2 cells: 10 s at 2.5 km.
  CHECK(alarms_from(1000, 2500, 2, 28, 60) == 0);
}

TEST_CASE("adaptive variants: a still release is not undone by the next frames' confirmation",
          "[detect][m1][m2][adaptive]") {
  // The translucent patch (still_veil_frame: grows until frame 20, then holds to the pixel, no
  // noise), seen through a 1000-px lens from distance_m. The growth rule's still release (8 cells x
  // cell x distance_m / 1000 / 0.5 m/s) takes its alarm 16 s after the outline froze, and the alarm
  // is not raised again while the patch holds: Method 2 confirms in one frame, Method 1 in 6, and
  // until the forty-first pass both raised it again (every other frame, every seventh). Method
  // 1's own setting (Method1Params::still_outline_cells 0): no release, the alarm stands, as a
  // lasting plume's base holds its outline. Returns the alarm frames from frame 40 on.
  const auto late_alarms = [](Method method, double distance_m, std::optional<double> cells) {
    const SceneMaps maps = ground_through_lens(distance_m, 1000);
    DetectorConfig c;
    c.method = method;
    c.variant = Variant::adaptive;
    // Method 1 has its own cell count; the others read the adaptations' shared one.
    if (cells && method == Method::m1) c.overrides["still_outline_cells"] = *cells;
    if (cells && method != Method::m1) c.adaptation_params.still_outline_cells = *cells;
    auto d = make_detector(c, maps);
    const AlarmTimes times = alarm_times(*d, 60, 40, still_veil_frame);
    CHECK(times.first_alarm_frame >= 10);
    CHECK(times.first_alarm_frame < 30);
    return times.late_alarms;
  };
  CHECK(late_alarms(Method::m1, 1000, std::nullopt) >= 15);
  CHECK(late_alarms(Method::m1, 1000, 8.0) == 0);
  // Method 2's cell is its 4-px bin: 16 s at 250 m.
  CHECK(late_alarms(Method::m2, 250, 0.0) >= 15);
  CHECK(late_alarms(Method::m2, 250, std::nullopt) == 0);
}

TEST_CASE("Method 3: a plume that has stopped growing keeps its alarm", "[detect][m3]") {
  // Grows from frame 10 to 30 (radius 8 to 18 px, base on row 160), then stays that size,
  // its opacity wavering as smoke's does, for 40 s: the dynamics raised the alarm, the
  // per-frame clues keep it.
  const cv::Mat bg = vigil::test::textured_background(kSize);
  auto d = make(Method::m3, Variant::standard);
  int first_alarm = -1, late_alarm_frames = 0;
  for (int k = 0; k < 70; ++k) {
    const int radius = 8 + std::clamp(k - 10, 0, 20) / 2;
    const double opacity = 0.65 + (k >= 30 ? 0.04 * ((k % 3) - 1) : 0.0);
    cv::Mat frame = bg;
    if (k >= 10)
      frame = vigil::test::with_plume(bg, {kSource.x, kBaseRow - radius}, radius, opacity);
    bool alarm = false;
    for (const auto& r : d->process(vigil::test::with_noise(frame, k), k).regions)
      alarm |= r.alarm && r.bbox.contains(kSource);
    if (alarm && first_alarm < 0) first_alarm = k;
    late_alarm_frames += alarm && k >= 45;
  }
  CHECK(first_alarm >= 10);
  CHECK(first_alarm < 30);
  CHECK(late_alarm_frames >= 20);  // of the 25 frames from 45 s on, 15 s after growth stopped
}

namespace {

// Frames of a thin plume under a cloud shadow: a column 4 px wide and 35 % opaque rises from row
// 160, 1 px a second from frame 10 to 40 (6 to 36 px tall), then stays, its opacity wavering as
// smoke's does; from frame 45 the land and the plume dim by dim_per_frame a frame at the plume's
// base, as a cloud shadow creeping over them does (seed 6's real-smoke25 dims 20 grey in 50 s),
// less with distance from it (a Gaussian of 50 px: a cloud's penumbra is wide). The plume stays
// lighter than the land around it.
cv::Mat shadowed_column_frame(const cv::Mat& bg, int k, bool plume, double dim_per_frame,
                              int plume_from = 10, double plume_opacity = 0.35) {
  cv::Mat frame = bg.clone();
  if (plume && k >= plume_from) {
    const int height_px = 6 + std::min(k - plume_from, 30);
    const double opacity = plume_opacity + (k >= plume_from + 30 ? 0.03 * ((k % 3) - 1) : 0.0);
    cv::Mat column = frame(cv::Rect(kSource.x - 2, kBaseRow - height_px, 4, height_px));
    cv::addWeighted(column, 1 - opacity, cv::Mat(column.size(), CV_8UC3, cv::Scalar::all(185)),
                    opacity, 0, column);
  }
  const double depth = dim_per_frame * std::max(k - 45, 0);
  for (int v = 0; v < frame.rows; ++v)
    for (int u = 0; u < frame.cols; ++u) {
      const double r2 = std::pow(u - kSource.x, 2) + std::pow(v - kBaseRow, 2);
      const double light = 1.0 - depth * std::exp(-r2 / (2 * 50.0 * 50.0));
      auto& p = frame.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c)
        p[c] = cv::saturate_cast<uchar>(p[c] * light);
    }
  return vigil::test::with_noise(frame, k);
}

struct ShadowedPlume {
  int first_alarm = -1;
  int shaded_alarm_frames = 0;    // of the 30 from 60 s on, alarm regions on the plume
  int shaded_context_frames = 0;  // of the same, frames whose plume region passed the context
  int alarms_without_plume = 0;   // the shadow alone
};

ShadowedPlume shadowed_plume(Variant variant, double dim_per_frame) {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const cv::Point in_plume(kSource.x, kBaseRow - 3);
  const SceneMaps maps = variant == Variant::adaptive ? flat_maps(kSize, 2.0) : SceneMaps{};
  auto d = make(Method::m3, variant, maps);
  auto quiet = make(Method::m3, variant, maps);
  ShadowedPlume o;
  for (int k = 0; k < 90; ++k) {
    bool alarm = false, context = false;
    for (const auto& r : d->process(shadowed_column_frame(bg, k, true, dim_per_frame), k).regions)
      if (r.bbox.contains(in_plume)) {
        alarm |= r.alarm;
        context |= (r.stages_passed & stage::context) != 0;
      }
    if (alarm && o.first_alarm < 0) o.first_alarm = k;
    o.shaded_alarm_frames += alarm && k >= 60;
    o.shaded_context_frames += context && k >= 60;
    for (const auto& r :
         quiet->process(shadowed_column_frame(bg, k, false, dim_per_frame), k).regions)
      o.alarms_without_plume += r.alarm;
  }
  return o;
}

}  // namespace

TEST_CASE("Method 3: a plume under a passing cloud shadow keeps its alarm", "[detect][m3]") {
  // By 60 s the ring around the plume's region lies 3-7 grey below the background, which lags
  // the shadow; the region, which takes in the land at the plume's base that the shadow darkens
  // most, has a mean change of 0 or below, yet above its ring's: it lifts the land only against
  // its ring. The shadow's core alone, darker than its ring, does not.
  // Without that reading (Method3::lifts_land) the standard variant keeps the alarm in 19 of
  // the 30 frames; in the adaptive variant, whose background is slower on land 5 km away, the
  // region passes the context in 18 at a slower shadow.
  const ShadowedPlume standard = shadowed_plume(Variant::standard, 0.008);
  CHECK(standard.first_alarm >= 10);
  CHECK(standard.first_alarm < 45);
  CHECK(standard.shaded_alarm_frames >= 28);
  CHECK(standard.alarms_without_plume == 0);  // the shadow darkens the land: no alarm
  const ShadowedPlume adaptive = shadowed_plume(Variant::adaptive, 0.006);
  CHECK(adaptive.first_alarm >= 10);
  CHECK(adaptive.first_alarm < 45);
  CHECK(adaptive.shaded_context_frames >= 28);
  CHECK(adaptive.shaded_alarm_frames >= 28);
  CHECK(adaptive.alarms_without_plume == 0);
}

namespace {

// A plume that rises under a cloud shadow already deepening: the shadow dims the land from frame
// 45 on (shadowed_column_frame), the column rises from frame 60. The frames with an alarm on the
// plume, the first of them, and the alarms elsewhere, with the plume and over the shadow alone.
struct RiseInShadow {
  int first_alarm = -1, plume_alarm_frames = 0, alarms_elsewhere = 0, alarms_without_plume = 0;
};

RiseInShadow rise_in_shadow(Variant variant, double opacity, double dim_per_frame,
                            double dimmed_lift_min) {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const cv::Point in_plume(kSource.x, kBaseRow - 3);
  const SceneMaps maps = variant == Variant::adaptive ? flat_maps(kSize, 2.0) : SceneMaps{};
  const std::map<std::string, double> overrides{{"dimmed_lift_min", dimmed_lift_min}};
  auto d = make(Method::m3, variant, maps, {}, overrides);
  auto quiet = make(Method::m3, variant, maps, {}, overrides);
  RiseInShadow o;
  for (int k = 0; k < 110; ++k) {
    for (const auto& r :
         d->process(shadowed_column_frame(bg, k, true, dim_per_frame, 60, opacity), k).regions) {
      if (!r.alarm) continue;
      if (!r.bbox.contains(in_plume)) {
        ++o.alarms_elsewhere;
        continue;
      }
      if (o.first_alarm < 0) o.first_alarm = k;
      ++o.plume_alarm_frames;
    }
    for (const auto& r :
         quiet->process(shadowed_column_frame(bg, k, false, dim_per_frame), k).regions)
      o.alarms_without_plume += r.alarm;
  }
  return o;
}

}  // namespace

TEST_CASE("Method 3: a plume rising under a deepening cloud shadow raises its alarm",
          "[detect][m3]") {
  // The land around the plume darkens faster than the background follows, and the plume's
  // region, which takes in the shadowed land at its base, darkens too, less than its ring: by
  // its own change it changes with its surroundings, against its ring it lightens the land.
  // With dimmed_lift_min 3 the surround test reads it against the ring, and the alarm is raised
  // 2 s after the plume appears; at 0 it is never raised.
  for (const auto& [variant, opacity, dim] :
       {std::tuple{Variant::adaptive, 0.35, 0.006}, std::tuple{Variant::standard, 0.45, 0.008}}) {
    const RiseInShadow on = rise_in_shadow(variant, opacity, dim, 3.0);
    CHECK(on.first_alarm >= 60);
    CHECK(on.first_alarm <= 70);
    CHECK(on.plume_alarm_frames >= 25);
    CHECK(on.alarms_elsewhere == 0);
    CHECK(on.alarms_without_plume == 0);  // the shadow alone darkens the land: no alarm
    const RiseInShadow off = rise_in_shadow(variant, opacity, dim, 0.0);
    CHECK(off.first_alarm == -1);
    CHECK(off.alarms_without_plume == 0);
  }
}

TEST_CASE("Method 2: persistence delays the alarm, many components are no alarm", "[detect][m2]") {
  auto d = make(Method::m2, Variant::standard);
  const Outcome o = run(*d, 40, 0.5);
  CHECK(o.alarm_on_plume);
  CHECK(o.first_alarm_frame >= 15);  // appears at 10 s, must stay active 5 s
  CHECK(o.first_alarm_frame <= 30);

  // Five plumes at once: more components than incipient smoke makes.
  auto many = make(Method::m2, Variant::standard);
  const cv::Mat bg = vigil::test::textured_background(kSize);
  int alarms = 0;
  for (int k = 0; k < 40; ++k) {
    cv::Mat frame = bg;
    if (k >= 10)
      for (int p = 0; p < 5; ++p)
        frame =
            vigil::test::with_plume(frame, {40 + 60 * p, 60 + 30 * (p % 2)}, 4 + (k - 10) / 2, 0.5);
    for (const auto& r : many->process(vigil::test::with_noise(frame, k), k).regions)
      alarms += r.alarm;
  }
  CHECK(alarms == 0);
}

TEST_CASE("frame times as Unix seconds give the alarms that times from 0 give", "[detect]") {
  // A mast stamps frames with the clock: 1.7e9 s. In float that is good to 128 s only, so a time
  // kept in float (as Method 2's "active since" once was) persists a bin at once, or too late.
  for (const Method m : {Method::m1, Method::m2, Method::m3})
    for (const Variant v : {Variant::standard, Variant::adaptive}) {
      CAPTURE(to_string(m), to_string(v));
      const SceneMaps maps = v == Variant::adaptive ? flat_maps(kSize, 2.0) : SceneMaps{};
      auto from_zero = make(m, v, maps);
      auto from_clock = make(m, v, maps);
      const Outcome zero = run(*from_zero, 40, 0.65);
      const Outcome clock = run(*from_clock, 40, 0.65, true, 1.7e9);
      REQUIRE(zero.alarm_on_plume);
      CHECK(clock.first_alarm_frame == zero.first_alarm_frame);
      CHECK(clock.alarm_frames == zero.alarm_frames);
    }
}

TEST_CASE("adaptive variants: 30 m^2 and FRI decide what the standard would alarm on",
          "[detect][adaptive]") {
  for (Method m : {Method::m1, Method::m2, Method::m3}) {
    INFO(to_string(m));
    const double opacity = m == Method::m3 ? 0.65 : 0.5;
    // At 2 m^2 per pixel the plume is well above 30 m^2: found, and located.
    auto big = make(m, Variant::adaptive, flat_maps(kSize, 2.0));
    CHECK(run(*big, 40, opacity).alarm_on_plume);
    // At 0.01 m^2 per pixel even the 1000-pixel plume of the end is 10 m^2: not a wildfire.
    auto tiny = make(m, Variant::adaptive, flat_maps(kSize, 0.01));
    CHECK(run(*tiny, 40, opacity).alarm_frames == 0);
    // Zero fire risk under it: rejected by the FRI verification only.
    auto no_risk = make(m, Variant::adaptive, flat_maps(kSize, 2.0, 0.0));
    CHECK(run(*no_risk, 40, opacity).alarm_frames == 0);
    AdaptationSwitches without_fri;
    without_fri.fri = false;
    auto fri_off = make(m, Variant::adaptive, flat_maps(kSize, 2.0, 0.0), without_fri);
    CHECK(run(*fri_off, 40, opacity).alarm_on_plume);
  }
}

TEST_CASE("adaptive variants: a plume rising from a crest is not a burst of the land behind",
          "[detect][adaptive]") {
  // The plume's base is on row 160. Seen against land far behind (500 m^2 per pixel) its growth
  // of ~50 pixels a second reads as ~25000 m^2/s, beyond mu + 6 sigma. A crest from row 162 on
  // (0.5 m^2 per pixel), which the plume's region does not reach, makes it tens: the crest is
  // the nearest the smoke may stand. The rule verifies an alarm before it is raised, so each
  // method confirms over 12 s here, longer than the rule's 5-s window.
  AdaptationSwitches growth_only = AdaptationSwitches::none();
  growth_only.growth = true;
  const std::map<Method, std::map<std::string, double>> slow_confirmation = {
      {Method::m1, {{"confirm_frames", 12}}},
      {Method::m2, {{"persistence_s", 12}}},
      {Method::m3, {{"confirm_frames", 12}}}};
  for (const auto& [m, overrides] : slow_confirmation) {
    INFO(to_string(m));
    auto behind_only = flat_maps(kSize, 500.0);
    auto with_crest = behind_only;
    with_crest.coverage_m2 = behind_only.coverage_m2.clone();
    with_crest.coverage_m2.rowRange(kBaseRow + 2, kSize.height).setTo(0.5f);
    const double opacity = m == Method::m3 ? 0.65 : 0.5;
    auto crest = make(m, Variant::adaptive, with_crest, growth_only, overrides);
    auto land = make(m, Variant::adaptive, behind_only, growth_only, overrides);
    const Outcome at_crest = run(*crest, 60, opacity);
    const Outcome at_land = run(*land, 60, opacity);
    CHECK(at_crest.alarm_on_plume);
    CHECK(at_land.alarm_frames == 0);
  }
}

namespace {

// A lake (no fire risk) down to row 152, land below.
SceneMaps lake_above_the_shore() {
  auto lake = flat_maps(kSize, 2.0);
  lake.pixel_class.rowRange(0, 153).setTo(3);
  lake.fri.rowRange(0, 153).setTo(0.0f);
  return lake;
}

// Frame k of a plume that rises from the shore (its part above row 152; its foot on row 152 has
// the land within the FRI rule's 2 px) from frame 10 on, drawn only down to last_row when `cut`.
cv::Mat shore_plume_frame(const cv::Mat& bg, int k, bool cut, int last_row) {
  cv::Mat frame = bg;
  if (k >= 10) {
    const int radius = 8 + (k - 10) / 2;
    frame = vigil::test::with_plume(bg, {kSource.x, kBaseRow - radius}, radius, 0.65);
    const int drawn_to = cut ? last_row : 152;
    const cv::Rect below(0, drawn_to + 1, kSize.width, kSize.height - drawn_to - 1);
    bg(below).copyTo(frame(below));
  }
  return vigil::test::with_noise(frame, k);
}

// The shore plume raises its alarm; cut_delay frames after the alarm only its part down to
// last_row is drawn, so once Method 3's running mean of the frames has let the lower part go,
// its region ends above the shore, as glitter's remnant does. Returns the alarm frames from 8
// frames after the cut on (the running mean's 0.7^8 = 6 % of the lower part).
int alarm_frames_after_leaving_the_shore(AdaptationSwitches on, int last_row, int cut_delay) {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  auto d = make(Method::m3, Variant::adaptive, lake_above_the_shore(), on);
  int first_alarm = -1, after = 0;
  for (int k = 0; k < 40; ++k) {
    const bool cut = first_alarm >= 0 && k >= first_alarm + cut_delay;
    bool alarm = false;
    for (const auto& r : d->process(shore_plume_frame(bg, k, cut, last_row), k).regions)
      alarm |= r.alarm;
    if (alarm && first_alarm < 0) first_alarm = k;
    after += alarm && first_alarm >= 0 && k >= first_alarm + cut_delay + 8;
  }
  REQUIRE(first_alarm >= 0);
  return after;
}

// The same plume, cut above the shore (at row 140) from frame cut_at on whether or not an alarm
// stands, seen by a Method 3 adaptive detector that raises an alarm only after `confirm_frames`
// passing frames in a row: its first alarm region and that region's frame, if any, and the
// frames until then in which a region of the plume was seen with its foot off the land.
struct FirstAlarmRegion {
  int frame = -1;
  Region region;
  int seen_off_land = 0;
};
FirstAlarmRegion first_alarm_of_a_plume_cut_at(int cut_at, double confirm_frames) {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  auto d = make(Method::m3, Variant::adaptive, lake_above_the_shore(), {},
                {{"confirm_frames", confirm_frames}});
  FirstAlarmRegion first;
  for (int k = 0; k < 70; ++k)
    for (auto& r : d->process(shore_plume_frame(bg, k, k >= cut_at, 140), k).regions) {
      if (!(r.bbox.x <= kSource.x && kSource.x < r.bbox.br().x)) continue;  // not the plume
      if (r.alarm) {
        first.frame = k;
        first.region = std::move(r);
        return first;
      }
      first.seen_off_land += !r.foot_on_land;
    }
  return first;
}

}  // namespace

TEST_CASE("Method 3 adaptive: an alarm whose region leaves the shore for the lake goes at once",
          "[detect][adaptive]") {
  // Two frames after the alarm the region ends 10 px above the shore. The FRI rule releases the
  // alarm in that frame; the method's own clues alone hold it for 10 failing frames. (Method 1
  // has no running mean, and its background's slow ghost of the lower part keeps its region on
  // the shore here.)
  CHECK(alarm_frames_after_leaving_the_shore({}, 140, 2) == 0);
  AdaptationSwitches no_fri;
  no_fri.fri = false;
  CHECK(alarm_frames_after_leaving_the_shore(no_fri, 140, 2) > 0);  // what the release is for
}

TEST_CASE("Method 3 adaptive: a plume that stood on the shore keeps its alarm when its foot lifts",
          "[detect][adaptive]") {
  // The region's foot lifts 3 px (to row 149: no land within the FRI rule's 2 px or the water
  // context's 3 px); without the track's kept foot (kKeptFootFrames, kKeptFootRisePx) the alarm
  // goes, as it does when the foot lifts 12 px.
  CHECK(alarm_frames_after_leaving_the_shore({}, 149, 5) >= 10);
  CHECK(alarm_frames_after_leaving_the_shore({}, 140, 5) == 0);
}

TEST_CASE("a track that stood on the shore keeps its risk when the smoke drifts over the lake",
          "[detect][adaptive]") {
  // Confirmation held back to 30 frames: the plume passes every test from frame 13 on, so its
  // alarm would come at frame 42. Cut at frame 34, its region leaves the shore at frame 40 after
  // some 29 frames on land (kSettledLandFrames 20): the alarm comes, over the lake, with the
  // shore's risk.
  const FirstAlarmRegion settled = first_alarm_of_a_plume_cut_at(34, 30);
  CHECK(settled.frame >= 40);
  CHECK_FALSE(settled.region.foot_on_land);
  CHECK(settled.region.foot_fri == Approx(0.6));
  // Cut at frame 22, it leaves the shore after some 17 frames on land and is seen over the lake
  // for the rest of the sequence without an alarm, as glitter is.
  const FirstAlarmRegion short_stay = first_alarm_of_a_plume_cut_at(22, 30);
  CHECK(short_stay.frame == -1);
  CHECK(short_stay.seen_off_land >= 30);
}

namespace {

// A plume that grows to a radius of 12 px and holds it, but for every third frame from frame 20
// on, on which it shows a radius of 9 px only (a faint edge the segmentation drops).
cv::Mat hovering_plume_frame(const cv::Mat& bg, int k) {
  if (k < 10) return vigil::test::with_noise(bg, k);
  int radius = std::min(8 + (k - 10) / 2, 12);
  if (k >= 20 && k % 3 == 0) radius = 9;
  return vigil::test::with_noise(
      vigil::test::with_plume(bg, {kSource.x, kBaseRow - radius}, radius, 0.5), k);
}

// Per frame, the pixel count of the region on the source (0: none), and the frames with an
// alarm on it, of a Method 1 adaptive detector with the min-area rule alone.
struct Hovering {
  std::vector<int> pixels;
  int alarm_frames = 0;
};
// A Method 1 adaptive detector's config with the min-area rule alone.
DetectorConfig m1_with_min_area_alone() {
  DetectorConfig c;
  c.method = Method::m1;
  c.variant = Variant::adaptive;
  c.adaptations = AdaptationSwitches::none();
  c.adaptations.min_area = true;
  return c;
}

Hovering run_hovering(float coverage_m2, double min_area_of_track) {
  DetectorConfig c = m1_with_min_area_alone();
  c.adaptation_params.min_area_of_track = min_area_of_track;
  auto d = make_detector(c, flat_maps(kSize, coverage_m2));
  const cv::Mat bg = vigil::test::textured_background(kSize);
  Hovering out;
  for (int k = 0; k < 60; ++k) {
    int pixels = 0;
    for (const auto& r : d->process(hovering_plume_frame(bg, k), k).regions)
      if (r.bbox.contains(kSource)) {
        pixels = std::max(pixels, r.pixel_count);
        out.alarm_frames += r.alarm;
      }
    out.pixels.push_back(pixels);
  }
  return out;
}

}  // namespace

TEST_CASE("adaptive variants: the 30 m^2 rule reads the largest area a track has measured",
          "[detect][adaptive]") {
  // At 1 m^2 per pixel every region passes: the pixel counts of the full and the thin frames.
  const Hovering measured = run_hovering(1.0f, 1.0);
  REQUIRE(measured.alarm_frames > 0);
  int full_px = INT_MAX, thin_px = 0;
  for (int k = 30; k < 60; ++k) {
    if (measured.pixels[k] == 0) continue;
    if (k % 3 == 0)
      thin_px = std::max(thin_px, measured.pixels[k]);
    else
      full_px = std::min(full_px, measured.pixels[k]);
  }
  REQUIRE(thin_px > 0);
  REQUIRE(full_px > thin_px);
  // A coverage at which the full frames measure 30 m^2 or more and the thin ones less.
  const float coverage_m2 = float(30.0 / std::sqrt(double(full_px) * thin_px));
  // Each frame's own area: a thin frame every three restarts the 6 consecutive passes Method 1
  // confirms over, and no alarm is raised.
  CHECK(run_hovering(coverage_m2, 0.0).alarm_frames == 0);
  // The track's largest: the plume was 30 m^2 and is smoke still.
  CHECK(run_hovering(coverage_m2, 1.0).alarm_frames >= 20);
}

namespace {

// A plume leaning over a skyline (row kSkylineRow; sky above it in the maps), segmented in two:
// a base disc of 6 px on the land below and, 12 rows above it, a body against the sky growing
// to 14 px. Per run of a Method 1 adaptive detector with the min-area rule alone: the frames
// with an alarm on the body and on the base, and the lowest ground row an alarm region had.
constexpr int kSkylineRow = 140;
struct Leaning {
  int body_alarm_frames = 0;
  int base_alarm_frames = 0;
  int alarm_ground_row = -1;
};
Leaning run_leaning(double sky_piece_measure, double skyline_foot_gap_px = 0.0,
                    double plume_piece_area = 1.0) {
  DetectorConfig c = m1_with_min_area_alone();
  c.adaptation_params.sky_piece_measure = sky_piece_measure;
  c.adaptation_params.skyline_foot_gap_px = skyline_foot_gap_px;
  c.adaptation_params.plume_piece_area = plume_piece_area;
  // 0.1 m^2 per pixel: the base, segmented with its feathered edge to about 200 px, measures
  // under 30 m^2, the body (300-800 px) over it.
  SceneMaps maps = flat_maps(kSize, 0.1);
  maps.pixel_class.rowRange(0, kSkylineRow).setTo(pixel_class::sky);
  maps.coverage_m2.rowRange(0, kSkylineRow).setTo(NAN);
  maps.distance_m.rowRange(0, kSkylineRow).setTo(NAN);
  maps.fri.rowRange(0, kSkylineRow).setTo(NAN);
  auto d = make_detector(c, maps);
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const cv::Point base(160, 152);
  Leaning out;
  for (int k = 0; k < 50; ++k) {
    cv::Mat frame = bg;
    const int body_radius = std::min(8 + (k - 10) / 2, 14);
    const cv::Point body(160, kSkylineRow - 6 - body_radius);
    if (k >= 10)
      frame = vigil::test::with_plume(vigil::test::with_plume(bg, base, 6, 0.5), body, body_radius,
                                      0.5);
    for (const auto& r : d->process(vigil::test::with_noise(frame, k), k).regions) {
      if (!r.alarm) continue;
      out.body_alarm_frames += r.bbox.contains(body);
      out.base_alarm_frames += r.bbox.contains(base);
      if (r.ground_px) out.alarm_ground_row = std::max(out.alarm_ground_row, r.ground_px->y);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("adaptive variants: a plume's body against the sky is measured at its base's ground",
          "[detect][adaptive]") {
  // Without the sky piece's measure the base is under 30 m^2 and the body has no area: no
  // alarm at all.
  const Leaning apart = run_leaning(0.0);
  CHECK(apart.body_alarm_frames == 0);
  CHECK(apart.alarm_ground_row == -1);
  // With it, the body is counted at the base's coverage and alarms, located where the base
  // stands on the land.
  const Leaning joined = run_leaning(1.0);
  CHECK(joined.body_alarm_frames >= 20);
  CHECK(joined.alarm_ground_row >= kSkylineRow);
  // And the base, under 30 m^2 alone, passes the rule as part of one plume with the body.
  CHECK(joined.base_alarm_frames >= 20);
  CHECK(run_leaning(1.0, 0.0, 0.0).base_alarm_frames == 0);
}

TEST_CASE("adaptive variants: a plume's body on the skyline is measured at the skyline",
          "[detect][adaptive]") {
  // The body's foot lies within 8 px above the skyline: with no piece's measure it is counted
  // at the skyline's coverage (0.1 m^2, its 300-800 px over 30 m^2) and alarms, located on the
  // skyline, not on the base below it (which alone is under 30 m^2 and raises none).
  const Leaning on_skyline = run_leaning(0.0, 8.0);
  CHECK(on_skyline.body_alarm_frames >= 20);
  CHECK(on_skyline.alarm_ground_row == kSkylineRow);
  // With a gap shorter than the body's lift above the skyline, nothing, as without the rule.
  CHECK(run_leaning(0.0, 1.0).body_alarm_frames == 0);
}

TEST_CASE("adaptive variants: the 30 m^2 rule raises an alarm, it does not release it",
          "[detect][adaptive]") {
  // Coverage 2 m^2 per pixel below row 125 and 0.001 above: the plume alarms while its top is
  // below that row, then, once it has risen past it (frame 30 on), its smallest coverage puts
  // it below 30 m^2 and the region fails the rule; the alarm stands. The rule reads each
  // frame's own area here (min_area_of_track 0): with the track's largest, the region passes it.
  for (Method m : {Method::m1, Method::m2, Method::m3}) {
    INFO(to_string(m));
    auto maps = flat_maps(kSize, 2.0);
    maps.coverage_m2.rowRange(0, 125).setTo(0.001f);
    DetectorConfig c;
    c.method = m;
    c.variant = Variant::adaptive;
    c.adaptation_params.min_area_of_track = 0;
    auto d = make_detector(c, maps);
    const cv::Mat bg = vigil::test::textured_background(kSize);
    const double opacity = m == Method::m3 ? 0.65 : 0.5;
    int first_alarm = -1, failing_alarmed = 0;
    bool alarmed_at_end = false;
    for (int k = 0; k < 60; ++k) {
      alarmed_at_end = false;
      for (const auto& r : d->process(plume_frame(bg, k, opacity), k).regions) {
        if (!r.alarm || !r.bbox.contains(kSource)) continue;
        alarmed_at_end = true;
        if (first_alarm < 0) first_alarm = k;
        failing_alarmed += !(r.stages_passed & stage::min_area);
      }
    }
    CHECK(first_alarm >= 10);
    CHECK(first_alarm < 30);
    CHECK(failing_alarmed >= 20);  // 30 frames above row 125, less the ones without a region
    CHECK(alarmed_at_end);
  }
}

TEST_CASE("alarm regions carry the map-derived measurements", "[detect][adaptive]") {
  auto d = make(Method::m1, Variant::adaptive, flat_maps(kSize, 2.0, 0.6));
  const cv::Mat bg = vigil::test::textured_background(kSize);
  std::optional<Region> alarm;
  for (int k = 0; k < 40 && !alarm; ++k)
    for (auto& r : d->process(plume_frame(bg, k, 0.5), k).regions)
      if (r.alarm) alarm = r;
  REQUIRE(alarm);
  CHECK(alarm->area_min_m2 == Approx(2.0 * alarm->pixel_count));
  CHECK(alarm->area_sum_m2 == Approx(alarm->area_min_m2));
  CHECK(alarm->mean_fri == Approx(0.6));
  CHECK(alarm->lat_deg.value() == 45.0);
  // flat_maps: distance 1 km + 9 km * u / 319 at column u.
  const double centre_m = 1000 + 9000.0 * kSource.x / 319;
  CHECK(alarm->distance_median_m == Approx(centre_m).margin(400));
  CHECK((alarm->stages_passed & stage::min_area));
  CHECK((alarm->stages_passed & stage::fri));
  CHECK((alarm->stages_passed & stage::confirmed));
}

TEST_CASE("bad input: no maps for adaptive, wrong frames, bad maps, unknown parameters",
          "[detect][errors]") {
  using vigil::test::message_of;
  CHECK_THAT(message_of<std::invalid_argument>([] { make(Method::m3, Variant::adaptive); }),
             Catch::Contains("adaptive variant needs the preset's maps"));
  auto no_fri = flat_maps(kSize, 2.0);
  no_fri.fri.release();
  CHECK_THAT(
      message_of<std::invalid_argument>([&] { make(Method::m1, Variant::adaptive, no_fri); }),
      Catch::Contains("fire risk layer"));
  AdaptationSwitches without_fri;
  without_fri.fri = false;
  CHECK_NOTHROW(make(Method::m1, Variant::adaptive, no_fri, without_fri));

  auto bad = flat_maps(kSize, 2.0);
  bad.coverage_m2(3, 3) = NAN;
  CHECK_THAT(message_of<std::invalid_argument>([&] { make(Method::m2, Variant::adaptive, bad); }),
             Catch::Contains("coverage"));

  auto d = make(Method::m1, Variant::standard);
  d->process(cv::Mat(kSize, CV_8UC3, cv::Scalar::all(90)), 0.0);
  CHECK_THAT(message_of<std::invalid_argument>(
                 [&] { d->process(cv::Mat(cv::Size(100, 80), CV_8UC3, cv::Scalar::all(90)), 1); }),
             Catch::Contains("100x80") && Catch::Contains("expected 320x240"));
  CHECK_THAT(message_of<std::invalid_argument>(
                 [&] { d->process(cv::Mat(kSize, CV_8UC1, cv::Scalar::all(90)), 1); }),
             Catch::Contains("8-bit, 3-channel BGR"));
  CHECK_THAT(message_of<std::invalid_argument>(
                 [&] { d->process(cv::Mat(kSize, CV_8UC3, cv::Scalar::all(90)), 0.0); }),
             Catch::Contains("times must increase"));
  auto maps_sized = make(Method::m3, Variant::adaptive, flat_maps(kSize, 2.0));
  CHECK_THAT(message_of<std::invalid_argument>([&] {
               maps_sized->process(cv::Mat(cv::Size(160, 120), CV_8UC3, cv::Scalar::all(90)), 0);
             }),
             Catch::Contains("expected 320x240"));

  DetectorConfig c;
  c.overrides["no_such_thing"] = 1;
  CHECK_THAT(message_of<std::invalid_argument>([&] { make_detector(c, {}); }),
             Catch::Contains("unknown parameter 'no_such_thing'") && Catch::Contains("alpha"));
  DetectorConfig frozen_input;
  frozen_input.method = Method::m3;
  frozen_input.variant = Variant::standard;
  frozen_input.overrides["input_alpha"] = 1;
  CHECK_THAT(message_of<std::invalid_argument>([&] { make_detector(frozen_input, {}); }),
             Catch::Contains("m3-standard: input_alpha must be in [0, 1)"));
  CHECK_THROWS_AS(parse_method("m4"), std::invalid_argument);
  CHECK(method_parameters(Method::m2).size() > 3);
}

TEST_CASE("Method 2 adaptive: bins only the lowered far thresholds see add no component",
          "[detect][m2][adaptive]") {
  // Four far patches (right edge, threshold 6 x 0.91 grey) whose blue rises from frame 5 on. A
  // near plume (left) must still alarm: five components would veto it (limit 3).
  //  - A step of exactly 6 grey: active at the adaptive far threshold, not at the base one
  //    (6 > 6 is false).
  //  - The same step, then a ramp of +1 grey every 4 frames. At the far threshold the patches
  //    stay active, so their reference is held at the old level and they soon rise more than 6
  //    grey above it. At the base threshold the reference follows the ramp (the gap stays below
  //    6), as it does in the standard variant: the component count must see that, not a
  //    reference the lowered thresholds held back.
  //  - A step of 7 grey: the patches count at the base threshold too, and the limit holds.
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const cv::Point source(60, 145);
  auto plume_alarms = [&](auto patch_rise_grey) {
    // The steps below are written for a base threshold of 6 grey (A.2's; the sweep's is 4).
    auto d = make(Method::m2, Variant::adaptive, flat_maps(kSize, 2.0), {}, {{"blue_rise", 6}});
    int alarms = 0;
    for (int k = 0; k < 40; ++k) {
      cv::Mat frame = bg.clone();
      if (k >= 5)
        for (int p = 0; p < 4; ++p) {
          cv::Mat patch = frame(cv::Rect(288, 20 + 40 * p, 12, 8));
          cv::add(patch, cv::Scalar(patch_rise_grey(k), 0, 0), patch);
        }
      const int radius = 8 + std::max(k - 10, 0) / 2;
      if (k >= 10)
        frame = vigil::test::with_plume(frame, {source.x, kBaseRow - radius}, radius, 0.5);
      for (const auto& r : d->process(frame, k).regions)
        alarms += r.alarm && r.bbox.contains(source);
    }
    return alarms;
  };
  CHECK(plume_alarms([](int) { return 6; }) >= 15);
  CHECK(plume_alarms([](int k) { return 6 + (k - 5) / 4; }) >= 15);
  CHECK(plume_alarms([](int) { return 7; }) == 0);
}

TEST_CASE("Method 3's running mean of the frames finds a faint plume the raw frames hide in noise",
          "[detect][m3]") {
  // Sensor noise of 8 grey: on the raw frames the Collins threshold settles near 5 x its mean
  // deviation, above the faint plume's contrast (0.15 x 65 grey); on the running mean (a = 0.7,
  // the default) the noise falls ~2.4x and the threshold with it. A static scene stays quiet either
  // way. The background: far terrain seen through grey haze.
  const cv::Mat bg = hazy_background(0.4, cv::Scalar(140, 140, 140));
  auto alarms = [&](double input_alpha, double opacity) {
    PlumeScene scene{bg, 60, opacity};
    scene.noise_sigma = 8.0;
    const AlarmCount n = standard_alarms(Method::m3, "input_alpha", input_alpha, scene);
    return opacity > 0 ? n.on_source : n.anywhere;
  };
  CHECK(alarms(0.7, 0.15) >= 30);  // of the 50 frames with the plume
  CHECK(alarms(0.0, 0.15) <= 10);
  CHECK(alarms(0.7, 0.0) == 0);
  CHECK(alarms(0.0, 0.0) == 0);
}

namespace {

// bg with each pixel's grey levels lowered by shade (empty: none), then blended toward a bluish
// white with weight alpha: haze, a thin plume or cloud light over the scene.
cv::Mat whitened(const cv::Mat& bg, const cv::Mat1f& alpha, const cv::Mat1f& shade = {}) {
  cv::Mat frame = bg.clone();
  const cv::Vec3f white(225, 215, 205);
  for (int v = 0; v < bg.rows; ++v)
    for (int u = 0; u < bg.cols; ++u) {
      const float a = alpha(v, u), dark = shade.empty() ? 0.0f : shade(v, u);
      auto& p = frame.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c)
        p[c] = cv::saturate_cast<uchar>((1 - a) * (p[c] - dark) + a * white[c]);
    }
  return frame;
}

// Far land through haze, and over it from frame 10 on a calm distant plume's column: 2 px wide,
// growing upwards from row kBaseRow by 1 px every 2 s from 6 px, its opacity coming up over
// `ramp_frames` frames to 0.4 of a bluish white. With `broad`, a soft-edged 150 x 24-px band
// instead, brightening the same way: a cloud shadow leaving the land, or haze thinning.
cv::Mat slow_brightening_frame(const cv::Mat& bg, int k, int ramp_frames, bool broad,
                               int column_width_px = 2) {
  if (k < 10) return vigil::test::with_noise(bg, k);
  const float opacity = 0.8f * std::min(1.0f, float(k - 10) / float(ramp_frames));
  cv::Mat1f alpha(bg.size(), 0.0f);
  if (broad) {
    alpha(cv::Rect(85, kBaseRow - 24, 150, 24)).setTo(opacity);
    cv::GaussianBlur(alpha, alpha, cv::Size(0, 0), 4.0);
  } else {
    for (int h = 0; h < 20; ++h)  // thinning upwards: as it thickens, its visible top rises
      alpha(cv::Rect(kSource.x, kBaseRow - 1 - h, column_width_px, 1))
          .setTo(opacity * (1 - h / 20.0f));
  }
  return vigil::test::with_noise(whitened(bg, alpha), k);
}

}  // namespace

TEST_CASE("Method 3's thin-change test finds a far plume's column that brightens slowly",
          "[detect][m3]") {
  const cv::Mat bg = hazy_background(0.3, cv::Scalar(165, 170, 160));
  const auto alarms = [&](double thin_width_px, int ramp_frames, bool broad, double rise_max = 0) {
    return method3_alarms({{"thin_width_px", thin_width_px}, {"rise_max", rise_max}}, 90,
                          [&](int k) { return slow_brightening_frame(bg, k, ramp_frames, broad); });
  };
  // The column comes up over 15 to 65 s: Collins' threshold, which follows 5x the background's
  // lag, outruns it; the thin-change test (the default) finds it.
  for (const int ramp_frames : {15, 35, 65}) {
    CAPTURE(ramp_frames);
    CHECK(alarms(9, ramp_frames, false) >= 30);  // of 80 frames
    // Over 15 s the column comes up fast enough for Collins' test in its first seconds, where
    // the young path (3 observations) raises the alarm before the threshold outruns it.
    if (ramp_frames > 15)
      CHECK(alarms(0, ramp_frames, false) == 0);
    else
      CHECK(alarms(0, ramp_frames, false) > 0);
  }
  // A broad band brightening as slowly (over 50 or 80 s: a cloud shadow leaving, haze thinning)
  // cancels in the thin-change test; limiting the rise of the first test's threshold instead
  // would raise an alarm on it. (Faster, over 15-35 s, the band's edges are found; over 25 s
  // Collins' test alone alarms on it too.)
  for (const int ramp_frames : {50, 80}) {
    CAPTURE(ramp_frames);
    CHECK(alarms(9, ramp_frames, true) == 0);
    CHECK(alarms(0, ramp_frames, true, 2) >= 40);
  }
}

TEST_CASE("Method 3 adaptive: the thin-change box widens where the ground is far",
          "[detect][adaptive]") {
  // The column above, 15 px wide: wider than the 9-px box, so that its change cancels in the
  // box's mean but at its edges. With the motion adaptation alone, on maps of ground 10-12 km
  // away the 23-px box applies (AdaptationParams::far_thin_box_px); on ground 1-2 km away it
  // does not. The threshold's +-10 % spans the view alike on both maps.
  const cv::Mat bg = hazy_background(0.3, cv::Scalar(165, 170, 160));
  AdaptationSwitches motion_only = AdaptationSwitches::none();
  motion_only.motion_threshold = true;
  const auto alarm_pixels = [&](double near_m, double far_m) {  // summed over the frames
    auto d =
        make(Method::m3, Variant::adaptive, flat_maps(kSize, 2.0, 0.6, near_m, far_m), motion_only);
    int n = 0;
    for (int k = 0; k < 90; ++k)
      for (const auto& r : d->process(slow_brightening_frame(bg, k, 35, false, 15), k).regions)
        if (r.alarm) n += r.pixel_count;
    return n;
  };
  // The alarm covers the column, not only its edges (at 19 px 9154 against 4889 pixels when
  // written; at 23 px, the twenty-fourth pass, 13339 against 4889).
  CHECK(alarm_pixels(10000, 12000) > 1.5 * alarm_pixels(1000, 2000));
}

namespace {
// Haze thickening by haze_per_frame of opacity a frame from t = 10 s over a wide band of the
// land, which holds a dark patch (a wood, a shadowed slope) of `dark` grey levels at its
// centre: the haze lightens the patch more than the brighter land around it, so the patch's
// centre is the first to beat the threshold and its region grows as the haze thickens.
cv::Mat haze_over_dark_patch_frame(const cv::Mat& bg, int k, float haze_per_frame, float dark) {
  const float opacity = std::min(0.6f, haze_per_frame * std::max(k - 10, 0));
  cv::Mat1f haze(bg.size(), 0.0f);
  haze(cv::Rect(40, 100, 240, 80)).setTo(opacity);
  cv::GaussianBlur(haze, haze, cv::Size(0, 0), 10.0);
  const cv::Point2f centre(kSource.x, kBaseRow - 10);
  const float sigma_px = 10;
  cv::Mat1f shade(bg.size());
  for (int v = 0; v < bg.rows; ++v)
    for (int u = 0; u < bg.cols; ++u) {
      const float r2 = (u - centre.x) * (u - centre.x) + (v - centre.y) * (v - centre.y);
      shade(v, u) = dark * std::exp(-r2 / (2 * sigma_px * sigma_px));
    }
  return vigil::test::with_noise(whitened(bg, haze, shade), k);
}
}  // namespace

TEST_CASE("Method 3: a dark patch that haze lightens with the land around it is no alarm",
          "[detect][m3]") {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const auto alarms = [&](const std::map<std::string, double>& overrides, float dark) {
    return method3_alarms(overrides, 60,
                          [&](int k) { return haze_over_dark_patch_frame(bg, k, 0.01f, dark); });
  };
  for (const float dark : {40.0f, 80.0f}) {
    CAPTURE(dark);
    // The patch's region grows in place, its top rising, lighter than what was there: without
    // the surround test it passes every other clue of Method 3.
    CHECK(alarms({{"surround_lift_ratio_max", 0}}, dark) > 0);
    // With it (the default) the patch is no alarm ...
    CHECK(alarms({}, dark) == 0);
  }
  // ... and a plume on land still is.
  auto d = make(Method::m3, Variant::standard);
  CHECK(run(*d, 40, 0.65).alarm_on_plume);
}

TEST_CASE("Method 3: a region that lightens the land as much as it darkens it is no alarm",
          "[detect][m3]") {
  // The test plume over hazy land (luma 156), in vertical stripes 4 px wide that alternate
  // between blends towards grey `light` and grey `dark`. Towards 180 and 100 the change takes
  // both signs and its mean stays just above 0, as along a dark wood's outline when the day dims
  // (seed 47's real-clear26); the region grows and rises in place and passes every other clue.
  const cv::Mat bg = hazy_background(0.3, cv::Scalar(150, 160, 150));
  const auto alarms = [&](double light, double dark, double coherence_min) {
    auto d = standard_with(Method::m3, {{"lift_coherence_min", coherence_min}});
    int on_source = 0;
    for (int k = 0; k < 40; ++k) {
      const int radius = 8 + std::max(k - 10, 0) / 2;
      const cv::Point centre(kSource.x, kBaseRow - radius);
      cv::Mat frame = bg.clone();
      if (k >= 10) {
        const cv::Mat lighter = vigil::test::with_plume(bg, centre, radius, 0.5, light);
        const cv::Mat darker = vigil::test::with_plume(bg, centre, radius, 0.5, dark);
        for (int u = 0; u < kSize.width; ++u)
          ((u / 4) % 2 ? darker : lighter).col(u).copyTo(frame.col(u));
      }
      for (const auto& r : d->process(vigil::test::with_noise(frame, k), k).regions)
        on_source += r.alarm && r.bbox.contains(kSource);
    }
    return on_source;
  };
  CHECK(alarms(180, 100, 0) > 0);  // the rule off: the mixed change passes as a lightening
  CHECK(alarms(180, 100, 0.3) == 0);
  // A plume that lightens every stripe, some by less, is one.
  CHECK(alarms(180, 170, 0.3) > 0);
}

namespace {

// Glitter on a lake (seed 1's clear22): a speck of 3 x 2 px from frame 10 that, from frame 22
// to 24, bursts into sparkles scattered over a box of 11 x 11 px standing on the speck's row, a
// new three of nine places each frame. The water is flat, so the sparkles pass the texture clue
// as the lake's do.
constexpr int kBurstFirstFrame = 22, kBurstLastFrame = 24;
cv::Mat glitter_frame(int k) {
  cv::Mat frame(kSize, CV_8UC3, cv::Scalar(95, 110, 105));
  const cv::Scalar sparkle(215, 215, 215);
  if (k >= 10) frame(cv::Rect(155, kBaseRow - 2, 3, 2)).setTo(sparkle);
  if (k >= kBurstFirstFrame && k <= kBurstLastFrame)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if ((i + 2 * j + k) % 3 == 0)
          frame(cv::Rect(151 + 5 * i, kBaseRow - 12 + 5 * j, 1, 1)).setTo(sparkle);
  return frame;
}

}  // namespace

TEST_CASE("Method 3: a speck that bursts into scattered sparkles raises no alarm while it bursts",
          "[detect][m3]") {
  // The burst grows the region's pixels and raises its top over the 8-s span, in place: it
  // passes the dynamics on its first frame. Its pixels fill a fifth of its box, where the
  // speck filled four fifths of its own, and the scatter rule keeps it from raising the alarm
  // while the speck is at the start of the dynamics' span (3 frames). After the burst the
  // running mean still shows the sparkles' fading trace, whose span starts in the burst: the
  // rule no longer holds it (on seed 1's clear22 the rule leaves 1 false-alarm frame of 4).
  const auto first_alarm = [](double scatter_fill_ratio_min) {
    auto d = standard_with(Method::m3, {{"scatter_fill_ratio_min", scatter_fill_ratio_min}});
    for (int k = 0; k < 40; ++k)
      for (const auto& r : d->process(glitter_frame(k), k).regions)
        if (r.alarm) return k;
    return -1;
  };
  CHECK(first_alarm(0) == kBurstFirstFrame);  // the rule off
  CHECK(first_alarm(0.35) == kBurstLastFrame + 1);
  // A plume still raises the alarm with the rule (the default).
  auto d = make(Method::m3, Variant::standard);
  CHECK(run(*d, 40, 0.5).alarm_on_plume);
}

namespace {

// A soft ridge line (an 8-px ramp from sky to land at row 120) that, from frame 10, stands
// raised by a growing offset (0.5 px, then 0.25 px more a second, up to 3 px) over a run of
// columns that widens by one a second: the mast's shake, not quite taken out by the
// stabiliser, leaves a band along the ridge (seed 3's clear18). The band grows and rises in
// place, its new pixels grey land seen against the sky.
cv::Mat raised_ridge_frame(int k) {
  cv::Mat frame(kSize, CV_8UC3);
  const cv::Vec3f sky(205, 195, 185), land(100, 120, 110);
  for (int u = 0; u < kSize.width; ++u) {
    const bool raised = k >= 10 && u >= 140 && u < 150 + std::min(k - 10, 30);
    const double offset_px = raised ? std::min(0.5 + 0.25 * (k - 10), 3.0) : 0.0;
    for (int v = 0; v < kSize.height; ++v) {
      const float land_share = float(std::clamp((v + offset_px - 116.0) / 8.0, 0.0, 1.0));
      const cv::Vec3f c = sky * (1 - land_share) + land * land_share;
      frame.at<cv::Vec3b>(v, u) =
          cv::Vec3b(cv::saturate_cast<uchar>(c[0]), cv::saturate_cast<uchar>(c[1]),
                    cv::saturate_cast<uchar>(c[2]));
    }
  }
  return frame;
}

}  // namespace

TEST_CASE("Method 3: a band that a shifted ridge line leaves is no alarm", "[detect][m3]") {
  // Its change is what a shift of the background by up to 3 px gives, which the shift test
  // (shift_explained_share over the region and 2 px around it) finds; every other clue passes
  // but the lift of a sky region's land part, which is off here: the band is mostly sky, and
  // its land part darkens, as land seen where the sky was does (with that test on, it too
  // refuses the band).
  const auto alarms = [](double shift_share_max, double sky_land_lift_share) {
    return method3_alarms(
        {{"shift_share_max", shift_share_max}, {"sky_land_lift_share", sky_land_lift_share}}, 40,
        raised_ridge_frame);
  };
  CHECK(alarms(0, 0) > 10);  // both tests off
  CHECK(alarms(0.7, 0) == 0);
  CHECK(alarms(0, 0.25) == 0);
}

namespace {

// A lake (the maps' water, above row kBaseRow) whose band along the shore lights up in glitter,
// as where a cloud's shadow leaves the water (seed 18's clear16): from frame 10 a lit strip of
// 81 px along the shore, and at each of its ends a column of 1-px sparkles 5 px apart that
// climbs by two a second. One region that grows and rises in place from the shore, its pixels
// filling a quarter of its box a second after the strip lights up and a sixteenth at frame 17,
// when the dynamics would raise its alarm.
cv::Mat sparse_band_frame(int k) {
  cv::Mat frame(kSize, CV_8UC3, cv::Scalar(120, 105, 95));
  frame(cv::Rect(0, kBaseRow, kSize.width, kSize.height - kBaseRow)).setTo(cv::Scalar(70, 110, 50));
  if (k >= 10) {
    const cv::Vec3b sparkle(200, 200, 200);
    frame(cv::Rect(120, kBaseRow - 1, 81, 1)).setTo(cv::Scalar(sparkle));
    for (int m = 1; m <= std::min(2 * (k - 9), 24); ++m)
      for (int u : {120, 200})
        frame.at<cv::Vec3b>(kBaseRow - 1 - 5 * m, u) = sparkle;
  }
  return vigil::test::with_noise(frame, k);
}

}  // namespace

TEST_CASE("Method 3 adaptive: a sparse band of sparkles on a lake raises no alarm",
          "[detect][m3]") {
  const SceneMaps shore = shore_maps();
  const auto alarms = [&](double water_fill_min) {
    return method3_adaptive_alarms(shore, "water_fill_min", water_fill_min, sparse_band_frame);
  };
  // The band stands on the shore, grows and rises in place and passes every other clue ...
  CHECK(alarms(0) > 10);  // the rule off
  // ... but its pixels fill less of its box than a plume's do.
  CHECK(alarms(0.15) == 0);  // the default
  // A shore fire's plume seen against the lake still raises the alarm.
  auto d = make(Method::m3, Variant::adaptive, shore);
  CHECK(run(*d, 40, 0.65).alarm_on_plume);
}

namespace {

// Maps of a hill 60 m away from row kBaseRow down, in front of land 5 km away, seen with
// f = 1423 px: a sway of 0.5 m spans 12 px on the hill (the blur's 9 at most), and the sway band
// (ParameterMaps::sway_band) covers rows 156-164, 4 either side of the crest.
SceneMaps near_crest_maps() {
  SceneMaps maps = flat_maps(kSize, 2.0);
  maps.focal_length_px = 1423;
  maps.distance_m.rowRange(0, kBaseRow).setTo(5000.0f);
  maps.distance_m.rowRange(kBaseRow, kSize.height).setTo(60.0f);
  return maps;
}

// Grey-green far land above the crest, a dark hill below, and from frame 10 a strip of the land
// just above the crest that lightens (towards grey 210) and widens by 3 px a second, its top
// rising a row every 4 s from 2 to 6 rows above the crest: a band of change along the crest, as
// the hill's swaying silhouette leaves behind (seed 59's clear22).
cv::Mat crest_band_frame(int k) {
  cv::Mat frame(kSize, CV_8UC3, cv::Scalar(140, 150, 145));
  frame.rowRange(kBaseRow, kSize.height).setTo(cv::Scalar(60, 100, 70));
  if (k >= 10) {
    const int height = std::min(2 + (k - 10) / 4, 6), width = std::min(20 + 3 * (k - 10), 200);
    cv::Mat strip = frame(cv::Rect(160 - width / 2, kBaseRow - height, width, height));
    cv::addWeighted(strip, 0.5, cv::Mat(strip.size(), CV_8UC3, cv::Scalar::all(210)), 0.5, 0,
                    strip);
  }
  return vigil::test::with_noise(frame, k);
}

}  // namespace

TEST_CASE(
    "Method 3 adaptive: a band of change along a crest where near vegetation sways is no "
    "alarm",
    "[detect][m3]") {
  const SceneMaps maps = near_crest_maps();
  const auto alarms = [&](double sway_band_share) {
    return method3_adaptive_alarms(maps, "sway_band_share", sway_band_share, crest_band_frame);
  };
  CHECK(alarms(0) > 10);  // the rule off: the band passes every other clue
  CHECK(alarms(0.5) == 0);
  // A plume rising from behind the crest raises the alarm once it stands above the band.
  auto d = make(Method::m3, Variant::adaptive, maps);
  CHECK(run(*d, 40, 0.65).alarm_on_plume);
}

TEST_CASE("Method 3 adaptive: on far ground the growth test reads a shorter span",
          "[detect][adaptive]") {
  // A plume growing from frame 10 on, without the young path (young_span_s 0), so that the
  // growth test waits for a region growth_span_s old. On ground 10-12 km away that span is
  // AdaptationParams::far_growth_span_s; on ground 1-2 km away it stays the base span (first
  // alarms at frames 15 and 18 when written).
  const cv::Mat bg = vigil::test::textured_background(kSize);
  AdaptationSwitches motion_only = AdaptationSwitches::none();
  motion_only.motion_threshold = true;
  const auto first_alarm = [&](double near_m, double far_m, double far_span_s) {
    DetectorConfig c;
    c.method = Method::m3;
    c.variant = Variant::adaptive;
    c.adaptations = motion_only;
    c.adaptation_params.far_growth_span_s = far_span_s;
    c.overrides["young_span_s"] = 0;
    auto d = make_detector(c, flat_maps(kSize, 2.0, 0.6, near_m, far_m));
    for (int k = 0; k < 40; ++k)
      for (const auto& r : d->process(plume_frame(bg, k, 0.65), k).regions)
        if (r.alarm && r.bbox.contains(kSource)) return k;
    return -1;
  };
  const double far_span_s = AdaptationParams{}.far_growth_span_s;
  const int far_default = first_alarm(10000, 12000, far_span_s);
  const int far_base = first_alarm(10000, 12000, 0);
  CAPTURE(far_default, far_base);
  REQUIRE(far_default >= 0);
  CHECK((far_base < 0 || far_default < far_base));
  CHECK(first_alarm(1000, 2000, far_span_s) == first_alarm(1000, 2000, 0));
}

namespace {

// A Method 3 adaptive detector with only the motion adaptation, on flat maps near_m-far_m
// away, with the given adaptation parameters and base overrides.
std::unique_ptr<Detector> far_ground_m3(double near_m, double far_m, const AdaptationParams& a,
                                        const std::map<std::string, double>& overrides = {}) {
  DetectorConfig c;
  c.overrides = overrides;
  c.method = Method::m3;
  c.variant = Variant::adaptive;
  c.adaptations = AdaptationSwitches::none();
  c.adaptations.motion_threshold = true;
  c.adaptation_params = a;
  return make_detector(c, flat_maps(kSize, 2.0, 0.6, near_m, far_m));
}

// Frames from switch_frame on, of `frames` frames of frame_at(k) with noise, on which an alarm
// region contains the source, after requiring that such a frame came before switch_frame.
template <class FrameAt>
int alarm_frames_after_raised(Detector& d, int frames, int switch_frame, FrameAt frame_at) {
  int before = 0, after = 0;
  for (int k = 0; k < frames; ++k) {
    bool alarm = false;
    for (const auto& r : d.process(vigil::test::with_noise(frame_at(k), k), k).regions)
      alarm = alarm || (r.alarm && r.bbox.contains(kSource));
    (k < switch_frame ? before : after) += alarm;
  }
  CAPTURE(before, after);
  REQUIRE(before > 0);
  return after;
}

}  // namespace

TEST_CASE("Method 3 adaptive: on far ground an alarm is reported from its second frame",
          "[detect][adaptive]") {
  // AdaptationParams::far_report_frame: its first frame is not shown; on near ground it is.
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const auto first_alarm = [&](double near_m, double far_m, double report_frame) {
    AdaptationParams a;
    a.far_report_frame = report_frame;
    auto d = far_ground_m3(near_m, far_m, a);
    for (int k = 0; k < 40; ++k)
      for (const auto& r : d->process(plume_frame(bg, k, 0.65), k).regions)
        if (r.alarm && r.bbox.contains(kSource)) return k;
    return -1;
  };
  const int far_at_once = first_alarm(10000, 12000, 1);
  CAPTURE(far_at_once);
  REQUIRE(far_at_once >= 0);
  CHECK(first_alarm(10000, 12000, 2) == far_at_once + 1);
  CHECK(first_alarm(1000, 2000, 2) == first_alarm(1000, 2000, 1));
}

TEST_CASE("Method 3 adaptive: on far ground an alarm goes once its region stops lifting",
          "[detect][adaptive]") {
  // A plume grows from frame 10 on and raises the alarm; from frame 30 the same disk is dark
  // (grey 40: the edge of a cloud shadow where the plume was), so that its region no longer
  // lifts the land and fails Method 3's context. With AdaptationParams::far_context_release
  // the alarm goes on far ground as soon as the running mean shows the dark disk (2 frames
  // when written); without it, or on near ground, it holds for the frames a raised alarm rides
  // out failing clues (9).
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const auto alarm_frames_after = [&](double near_m, double far_m, double release) {
    AdaptationParams a;
    a.far_context_release = release;
    auto d = far_ground_m3(near_m, far_m, a);
    CAPTURE(near_m, release);
    return alarm_frames_after_raised(*d, 40, 30, [&](int k) {
      const int radius = 8 + (std::min(k, 30) - 10) / 2;
      const cv::Point centre(kSource.x, kBaseRow - radius);
      return k < 10   ? bg
             : k < 30 ? vigil::test::with_plume(bg, centre, radius, 0.65)
                      : vigil::test::with_plume(bg, centre, radius, 0.65, 40);
    });
  };
  const int far_released = alarm_frames_after(10000, 12000, 1);
  const int far_held = alarm_frames_after(10000, 12000, 0);
  CAPTURE(far_released, far_held);
  CHECK(far_released <= 3);
  CHECK(far_held >= far_released + 5);
  CHECK(alarm_frames_after(1000, 2000, 1) == alarm_frames_after(1000, 2000, 0));
}

TEST_CASE("Method 3 adaptive: on far ground the height rule asks less", "[detect][adaptive]") {
  // A plume grows from frame 10 on and raises the alarm; from frame 30 on it is a grey layer
  // 1 px high at its base (a far plume spread flat in calm air), on a band of flat land (so
  // that its texture and colour pass), which the pre-filter and the running mean segment 3 px
  // high. With Method 3's height rule at 4 px here (min_height_px; 3 by default, where the
  // layer would pass it), the layer fails it from frame 30 on: with
  // AdaptationParams::far_min_height_px at 3 (2 by default) the far alarm stays (the rule also
  // holds for raising an alarm there, which this scene does not reach); at the
  // method's minimum (0), or on near ground, it goes after the frames a raised alarm rides out
  // failing clues (30 and 17 of the 30 frames when written).
  cv::Mat bg = vigil::test::textured_background(kSize);
  bg(cv::Rect(0, kSource.y - 4, kSize.width, 9)).setTo(cv::Scalar(100, 110, 105));
  const auto alarm_frames_after = [&](double near_m, double far_m, double keep_height_px) {
    AdaptationParams a;
    a.far_min_height_px = keep_height_px;
    auto d = far_ground_m3(near_m, far_m, a, {{"min_height_px", 4}});
    CAPTURE(near_m, keep_height_px);
    return alarm_frames_after_raised(*d, 60, 30, [&](int k) {
      const int radius = 8 + (std::min(k, 30) - 10) / 2;
      cv::Mat frame = bg.clone();
      if (k >= 10 && k < 30) {
        frame = vigil::test::with_plume(bg, {kSource.x, kBaseRow - radius}, radius, 0.65);
      } else if (k >= 30) {
        const cv::Rect layer(kSource.x - radius, kSource.y, 2 * radius, 1);
        cv::Mat grey(layer.size(), frame.type(), cv::Scalar(185, 185, 185));
        cv::addWeighted(frame(layer), 0.35, grey, 0.65, 0, frame(layer));
      }
      return frame;
    });
  };
  const int far_kept = alarm_frames_after(10000, 12000, 3);
  const int far_base = alarm_frames_after(10000, 12000, 0);
  CAPTURE(far_kept, far_base);
  CHECK(far_kept >= far_base + 10);
  CHECK(alarm_frames_after(1000, 2000, 3) == alarm_frames_after(1000, 2000, 0));
}

namespace {

// The frames from from_frame on with an alarm on the plume, of a detector of method and variant
// (the adaptive variant on maps of 2 m^2 per pixel and FRI 0.6, where the plume passes every
// rule) over 90 frames of frame_at(bg, k, radius): a plume that grows from frame 10 to 30 (radius
// 8 to 18 px, base on row 160), then stays that size.
int late_alarm_frames(Method method, Variant variant,
                      const std::map<std::string, double>& overrides, int from_frame,
                      const std::function<cv::Mat(const cv::Mat&, int, int)>& frame_at) {
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const SceneMaps maps = variant == Variant::adaptive ? flat_maps(kSize, 2.0) : SceneMaps{};
  auto d = make(method, variant, maps, {}, overrides);
  int alarm_frames = 0;
  for (int k = 0; k < 90; ++k) {
    const int radius = 8 + std::clamp(k - 10, 0, 20) / 2;
    bool alarm = false;
    for (const auto& r : d->process(vigil::test::with_noise(frame_at(bg, k, radius), k), k).regions)
      alarm |= r.alarm && r.bbox.contains(kSource);
    alarm_frames += alarm && k >= from_frame;
  }
  return alarm_frames;
}

// Method 1 on that plume, its opacity wavering; from frame 45 its inside takes a coarse texture
// (2-px squares of +-50 grey), as a plume that takes in the edges of the land behind it does,
// and the energy clue fails (e_n / e_b over its upper bound): the vote is 3 of the 4 needed. The
// frames from 45 on with an alarm on the plume.
int m1_alarm_frames_after_texture(Variant variant, double keep_vote_min) {
  return late_alarm_frames(
      Method::m1, variant, {{"keep_vote_min", keep_vote_min}}, 45,
      [](const cv::Mat& bg, int k, int radius) {
        const double opacity = 0.5 + (k >= 30 ? 0.04 * ((k % 3) - 1) : 0.0);
        const cv::Point centre(kSource.x, kBaseRow - radius);
        cv::Mat frame = bg;
        if (k >= 10) frame = vigil::test::with_plume(bg, centre, radius, opacity);
        if (k >= 45)
          for (int v = centre.y - radius; v <= centre.y + radius; ++v)
            for (int u = centre.x - radius; u <= centre.x + radius; ++u) {
              if (std::pow(u - centre.x, 2) + std::pow(v - centre.y, 2) > std::pow(radius - 2, 2))
                continue;
              auto& p = frame.at<cv::Vec3b>(v, u);
              const int step = (u / 2 + v / 2) % 2 ? 50 : -50;
              for (int c = 0; c < 3; ++c)
                p[c] = cv::saturate_cast<uchar>(p[c] + step);
            }
        return frame;
      });
}

// Method 1 on that plume, which in every other frame lightens the land by adding to its three
// channels alike, where in the frames between it blends the land toward its grey: the chroma
// clue fails in those frames (the land's Cb and Cr stay as they were) and the vote flickers
// between 4 and 3, before the alarm as after. Its texture is read over the blocks its outline
// crosses alone (energy_interior_blocks_min 0), which its step fails: inside it the clue passes
// and the vote would not fall to 3. The frames with an alarm on the plume.
int m1_alarm_frames_flickering(Variant variant, double hold_vote_min) {
  return late_alarm_frames(Method::m1, variant,
                           {{"hold_vote_min", hold_vote_min}, {"energy_interior_blocks_min", 0}}, 0,
                           [](const cv::Mat& bg, int k, int radius) {
                             const cv::Point centre(kSource.x, kBaseRow - radius);
                             if (k < 10) return bg;
                             cv::Mat frame = vigil::test::with_plume(bg, centre, radius, 0.5);
                             if (k % 2 == 0) return frame;
                             cv::Mat1b luma_bg, luma_plume;
                             cv::cvtColor(bg, luma_bg, cv::COLOR_BGR2GRAY);
                             cv::cvtColor(frame, luma_plume, cv::COLOR_BGR2GRAY);
                             cv::Mat added = bg.clone();
                             for (int v = 0; v < bg.rows; ++v)
                               for (int u = 0; u < bg.cols; ++u) {
                                 const int lift = int(luma_plume(v, u)) - int(luma_bg(v, u));
                                 auto& p = added.at<cv::Vec3b>(v, u);
                                 for (int c = 0; c < 3; ++c)
                                   p[c] = cv::saturate_cast<uchar>(p[c] + lift);
                               }
                             return added;
                           });
}

}  // namespace

TEST_CASE("Method 1 adaptive: a raised alarm is kept on a vote of 3 while the rules hold",
          "[detect][m1][adaptive]") {
  // The adaptive variant keeps it for the 45 frames from 45 s on: motion, chroma and convexity
  // still vote, and the plume passes the 30 m^2, growth and FRI rules.
  CHECK(m1_alarm_frames_after_texture(Variant::adaptive, 3.0) == 45);
  // At keep_vote_min 0 its vote's falls to 3 release it within 20 frames.
  CHECK(m1_alarm_frames_after_texture(Variant::adaptive, 0.0) <= 20);
  // The standard variant, which has no rules to vouch for the weaker vote, releases it 10
  // frames after the vote fell to 3, at any keep_vote_min.
  const int standard_released = m1_alarm_frames_after_texture(Variant::standard, 3.0);
  CHECK(standard_released <= 10);
  CHECK(standard_released == m1_alarm_frames_after_texture(Variant::standard, 0.0));
}

TEST_CASE("Method 1: a frame on a vote of 3 holds the confirmation count", "[detect][m1]") {
  // The plume's vote is 4 in every other frame and 3 in the frames between: 6 consecutive passes
  // never come. Held by the frames on 3 (and, in the adaptive variant, by the rules), the count
  // reaches 6 and the alarm is raised; then it stays (no ten failing frames in a row).
  for (const Variant variant : {Variant::standard, Variant::adaptive})
    CHECK(m1_alarm_frames_flickering(variant, 3.0) >= 60);  // of the plume's 80 frames
  // Reset by them without it: no alarm.
  CHECK(m1_alarm_frames_flickering(Variant::adaptive, 0.0) == 0);
  CHECK(m1_alarm_frames_flickering(Variant::standard, 0.0) == 0);
}

namespace {

// Method 3 on that plume, its opacity wavering; from frame 45 it is a darker grey (85, the land's
// luma 91 under it), as a lasting plume the background has learnt: the region no longer
// lightens the land. The frames from 60 on with an alarm on the plume.
int m3_alarm_frames_once_learnt(Variant variant, double keep_without_lift) {
  return late_alarm_frames(Method::m3, variant, {{"keep_without_lift", keep_without_lift}}, 60,
                           [](const cv::Mat& bg, int k, int radius) {
                             const double opacity = 0.65 + (k >= 30 ? 0.04 * ((k % 3) - 1) : 0.0);
                             if (k < 10) return bg;
                             return vigil::test::with_plume(bg, {kSource.x, kBaseRow - radius},
                                                            radius, opacity, k >= 45 ? 85 : 185);
                           });
}

}  // namespace

TEST_CASE(
    "Method 3 adaptive: a raised alarm that no longer lifts the land is kept while the "
    "rules hold",
    "[detect][m3][adaptive]") {
  // Kept for the 30 frames from 60 s on: colour and texture still pass, the region stands on
  // land, and the plume passes the 30 m^2, growth and FRI rules.
  CHECK(m3_alarm_frames_once_learnt(Variant::adaptive, 1.0) == 30);
  // Released without it, as the standard variant, which has no rules, releases it either way.
  CHECK(m3_alarm_frames_once_learnt(Variant::adaptive, 0.0) == 0);
  CHECK(m3_alarm_frames_once_learnt(Variant::standard, 1.0) == 0);
}

namespace {

// Method 2 on that plume; from frame 45 it thins from its edges, its radius falling 1 px every 4
// frames (18 to 8 px), its base where it was, as a lasting plume's outer bins lose the smoke: the
// bins shrink, and the growth constraint (0 <= dA) fails. The frames from 50 on with an alarm on
// the plume.
int m2_alarm_frames_while_thinning(Variant variant, double keep_without_growth) {
  return late_alarm_frames(Method::m2, variant, {{"keep_without_growth", keep_without_growth}}, 50,
                           [](const cv::Mat& bg, int k, int radius) {
                             if (k < 10) return bg;
                             const int r = k < 45 ? radius : std::max(radius - (k - 45) / 4, 8);
                             return vigil::test::with_plume(bg, {kSource.x, kBaseRow - r}, r, 0.65);
                           });
}

}  // namespace

TEST_CASE("Method 2: a raised alarm whose bins shrink is kept", "[detect][m2]") {
  // Kept for the 40 frames from 50 s on in both variants: one component, no burst, and in the
  // adaptive variant the plume passes the 30 m^2, growth and FRI rules the raise asked.
  for (const Variant variant : {Variant::standard, Variant::adaptive}) {
    CHECK(m2_alarm_frames_while_thinning(variant, 1.0) == 40);
    // Released within 10 frames of the shrinking without it.
    CHECK(m2_alarm_frames_while_thinning(variant, 0.0) <= 10);
  }
}

namespace {

// Frames 10-59 of a small plume held in place: a disc of radius 3 px and 30 % opacity, lighter
// than the land, its edge feathered over 0.7 px (a far plume's few pixels). The frames whose
// region on it passes the method's texture clue, read inside it at energy_interior_blocks_min.
int small_plume_texture_frames(Method method, double interior_blocks_min) {
  const int radius_px = 3;
  const float opacity = 0.3f;
  const cv::Mat bg = vigil::test::textured_background(kSize);
  const cv::Point centre(kSource.x, kBaseRow - radius_px);
  cv::Mat1f alpha(kSize, 0.0f);
  cv::circle(alpha, centre, radius_px, opacity, cv::FILLED);
  cv::GaussianBlur(alpha, alpha, cv::Size(0, 0), 0.7);
  cv::Mat plume = bg.clone();
  for (int v = 0; v < kSize.height; ++v)
    for (int u = 0; u < kSize.width; ++u) {
      auto& p = plume.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c)
        p[c] = cv::saturate_cast<uchar>((1 - alpha(v, u)) * p[c] + alpha(v, u) * 200);
    }
  auto d = standard_with(method, {{"energy_interior_blocks_min", interior_blocks_min}});
  int texture_frames = 0;
  for (int k = 0; k < 60; ++k)
    for (const auto& r : d->process(vigil::test::with_noise(k >= 10 ? plume : bg, k), k).regions)
      texture_frames += r.bbox.contains(centre) && (r.stages_passed & stage::energy) != 0;
  return texture_frames;
}

}  // namespace

TEST_CASE("Methods 1 and 3: a small plume's texture is read inside its outline",
          "[detect][m1][m3]") {
  // Over the blocks its outline crosses, the step from the land to the lighter plume raises the
  // region's wavelet energy above 1.8 times the background's in most frames; inside it, the land
  // seen through the veil has less texture than before.
  for (const Method method : {Method::m1, Method::m3}) {
    CAPTURE(int(method));
    CHECK(small_plume_texture_frames(method, 1.0) >= 30);
    CHECK(small_plume_texture_frames(method, 0.0) <= 10);
  }
}
