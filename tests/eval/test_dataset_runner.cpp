// The dataset format, import, and the evaluation runner with the frame-difference floor.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "../detect/scenes.hpp"
#include "expect_error.hpp"
#include "test_support.hpp"
#include "vigil/detect/methods.hpp"
#include "vigil/eval/runner.hpp"

using namespace vigil::eval;
namespace fs = std::filesystem;

namespace {

cv::Mat textured(int w, int h) {
  cv::Mat3b m(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m(y, x) = cv::Vec3b(uchar(60 + (x * 7 + y * 13) % 40), uchar(90 + (x * 3) % 30), 70);
  return m;
}

// Six frames: nothing for three, then a bright blob that appears, grows, and stays the same;
// its apparent contrast 0.03, 0.25 and 0.12, or unknown.
Dataset smoke_sequence(const fs::path& dir, bool with_contrast = true) {
  Dataset d;
  d.dir = dir;
  d.sequence_id = "smoke";
  fs::create_directories(dir / "frames");
  fs::create_directories(dir / "masks");
  const int radius[] = {0, 0, 0, 5, 9, 9};
  for (int k = 0; k < 6; ++k) {
    cv::Mat frame = textured(64, 48);
    cv::Mat1b mask(48, 64, uchar(0));
    if (radius[k]) {
      cv::circle(frame, {32, 24}, radius[k], cv::Scalar(220, 220, 220), cv::FILLED);
      cv::circle(mask, {32, 24}, radius[k], 255, cv::FILLED);
    }
    FrameEntry f;
    f.image = "frames/" + std::to_string(k) + ".png";
    f.t_s = k;
    f.smoke = radius[k] > 0;
    cv::imwrite((dir / f.image).string(), frame);
    if (f.smoke) {
      f.mask = "masks/" + std::to_string(k) + ".png";
      cv::imwrite((dir / *f.mask).string(), mask);
      f.smoke_distance_m = 500.0 * k - 500;  // 1000, 1500, 2000 m
      if (with_contrast) f.smoke_contrast = k == 3 ? 0.03 : k == 4 ? 0.25 : 0.12;
    }
    d.frames.push_back(f);
  }
  write_manifest(d);
  return d;
}

Dataset quiet_sequence(const fs::path& dir) {
  Dataset d;
  d.dir = dir;
  d.sequence_id = "quiet";
  fs::create_directories(dir / "frames");
  for (int k = 0; k < 4; ++k) {
    FrameEntry f;
    f.image = "frames/" + std::to_string(k) + ".png";
    f.t_s = k;
    cv::imwrite((dir / f.image).string(), textured(64, 48));
    d.frames.push_back(f);
  }
  write_manifest(d);
  return d;
}

std::string error_of(const fs::path& dir, bool check_images = false) {
  return vigil::test::message_of<DatasetError>([&] { load_dataset(dir, {check_images}); });
}

DetectorFactory floor_factory() {
  return [](const Dataset&) { return std::make_unique<vigil::detect::FrameDifferenceFloor>(); };
}

// Alarms on the smoke sequence's blob (frames 3-5) placed 1100 m away, a region on the smoke that
// is not an alarm placed 9 km away, and an alarm off the smoke placed 5 km away: the fixture for
// the placement measure.
class PlacedAlarms : public vigil::detect::Detector {
 public:
  std::string name() const override { return "placed"; }
  vigil::detect::FrameResult process(const cv::Mat&, double t_s) override {
    vigil::detect::FrameResult out;
    if (t_s < 3) return out;
    const auto region = [](cv::Rect box, bool alarm, double ground_distance_m) {
      vigil::detect::Region r;
      r.bbox = box;
      r.mask = cv::Mat1b(box.size(), 255);
      r.pixel_count = box.area();
      r.alarm = alarm;
      r.ground_px = cv::Point(box.x, box.y + box.height - 1);
      r.ground_distance_m = ground_distance_m;
      r.stages_passed = alarm ? vigil::detect::stage::motion | vigil::detect::stage::fri : 0;
      return r;
    };
    out.regions = {region({30, 22, 5, 5}, true, 1100), region({28, 20, 4, 4}, false, 9000),
                   region({0, 0, 4, 4}, true, 5000)};
    return out;
  }
};

// A mast's view shaken by a known shift per frame, px, written into the manifest (shake_px) as the
// simulator writes it: sky above a ridge line on row 150 and textured land below (the stabiliser's
// test scene, tests/detect/test_stabiliser.cpp), moved bilinearly by the shake, with fresh sensor
// noise per frame.
Dataset shaken_sequence(const fs::path& dir, const std::string& id,
                        const std::vector<cv::Point2d>& shakes_px) {
  Dataset d;
  d.dir = dir;
  d.sequence_id = id;
  fs::create_directories(dir / "frames");
  cv::Mat view = vigil::test::textured_background(cv::Size(480, 360));
  view(cv::Rect(0, 0, 480, 150)).setTo(cv::Scalar(215, 200, 185));
  for (std::size_t k = 0; k < shakes_px.size(); ++k) {
    cv::Mat frame;
    cv::warpAffine(view, frame, cv::Matx23d(1, 0, shakes_px[k].x, 0, 1, shakes_px[k].y),
                   view.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    FrameEntry f;
    f.image = "frames/" + std::to_string(k) + ".png";
    f.t_s = double(k);
    f.shake_px = shakes_px[k];
    cv::imwrite((dir / f.image).string(), vigil::test::with_noise(frame, int(k)));
    d.frames.push_back(f);
  }
  write_manifest(d);
  return d;
}

}  // namespace

TEST_CASE("a manifest round-trips", "[dataset]") {
  vigil::test::TempDir dir;
  const Dataset written = smoke_sequence(dir.path() / "s");
  const Dataset read = load_dataset(dir.path() / "s", {true});
  REQUIRE(read.frames.size() == 6);
  CHECK(read.sequence_id == "smoke");
  CHECK(read.frames[4].smoke);
  CHECK(read.frames[4].mask.value() == "masks/4.png");
  CHECK(read.frames[4].smoke_distance_m.value() == 1500.0);
  CHECK(read.frames[4].smoke_contrast.value() == 0.25);
  CHECK_FALSE(read.frames[0].smoke_contrast.has_value());
  CHECK_FALSE(read.frames[0].mask.has_value());
  CHECK_FALSE(read.source.has_value());
  CHECK_FALSE(read.frames[0].shake_px.has_value());
  const Dataset shaken = shaken_sequence(dir.path() / "shaken", "shaken", {{0, 0}, {0.75, -0.5}});
  const Dataset shaken_read = load_dataset(dir.path() / "shaken");
  CHECK(shaken_read.frames[1].shake_px.value() == cv::Point2d(0.75, -0.5));
}

TEST_CASE("bad manifests are rejected with the file and the reason", "[dataset]") {
  vigil::test::TempDir dir;
  const fs::path s = dir.path() / "s";
  smoke_sequence(s);
  const std::string manifest = (s / "manifest.json").string();
  SECTION("a missing frame") {
    fs::remove(s / "frames/2.png");
    CHECK_THAT(error_of(s), Catch::Contains(manifest) &&
                                Catch::Contains("frames[2]: image 'frames/2.png' is missing"));
  }
  SECTION("a mask of the wrong size") {
    cv::imwrite((s / "masks/4.png").string(), cv::Mat1b(10, 10, uchar(0)));
    CHECK_THAT(error_of(s, true),
               Catch::Contains("frames[4]: mask 'masks/4.png' is 10x10, the image 64x48"));
  }
  SECTION("an unknown schema") {
    auto j = nlohmann::json::parse(std::ifstream(manifest));
    j["schema"] = 7;
    std::ofstream(manifest) << j.dump();
    CHECK_THAT(error_of(s), Catch::Contains(manifest) && Catch::Contains("unknown schema 7"));
  }
  SECTION("a shake that is not two finite numbers") {
    for (const char* shake : {"[1]", "[1, \"a\"]", "3", "[1, 2, 3]"}) {
      CAPTURE(shake);
      auto j = nlohmann::json::parse(std::ifstream(manifest));
      j["frames"][1]["shake_px"] = nlohmann::json::parse(shake);
      std::ofstream(manifest) << j.dump();
      CHECK_THAT(error_of(s), Catch::Contains(manifest) &&
                                  Catch::Contains("frames[1]: 'shake_px' must be [dx, dy]"));
    }
  }
  SECTION("not JSON") {
    std::ofstream(manifest) << "{ nope";
    CHECK_THAT(error_of(s), Catch::Contains("not JSON"));
  }
}

TEST_CASE("import a folder of frames and BMP masks where black marks smoke", "[dataset]") {
  vigil::test::TempDir dir;
  fs::create_directories(dir.path() / "in/frames");
  fs::create_directories(dir.path() / "in/masks");
  for (int k = 0; k < 3; ++k) {
    cv::imwrite((dir.path() / ("in/frames/f" + std::to_string(k) + ".jpg")).string(),
                textured(40, 30));
    cv::Mat1b mask(30, 40, uchar(255));
    if (k == 2) cv::rectangle(mask, cv::Rect(5, 5, 10, 8), 0, cv::FILLED);  // smoke in black
    cv::imwrite((dir.path() / ("in/masks/f" + std::to_string(k) + ".bmp")).string(), mask);
  }
  ImportOptions o;
  o.frames_dir = dir.path() / "in/frames";
  o.masks_dir = dir.path() / "in/masks";
  o.smoke_is_black = true;
  o.fps = 2.0;
  o.out_dir = dir.path() / "out";
  import_dataset(o);
  const Dataset d = load_dataset(dir.path() / "out", {true});
  REQUIRE(d.frames.size() == 3);
  CHECK(d.frames[1].t_s == 0.5);
  CHECK_FALSE(d.frames[1].smoke);
  CHECK(d.frames[2].smoke);
  const cv::Mat1b mask = cv::imread(d.path_of(*d.frames[2].mask).string(), cv::IMREAD_GRAYSCALE);
  CHECK(mask(9, 9) == 255);  // inverted: 255 = smoke
  CHECK(mask(25, 35) == 0);
  CHECK(cv::countNonZero(mask) == 80);
}

TEST_CASE("the runner scores the floor detector frame by frame", "[runner]") {
  vigil::test::TempDir dir;
  const std::vector<Dataset> data = {smoke_sequence(dir.path() / "s"),
                                     quiet_sequence(dir.path() / "q")};
  RunOptions options;
  options.report_dir = dir.path() / "report";
  const RunOutcome run = run_evaluation(data, "floor", "standard", floor_factory(), options);
  // Smoke appears (3) and grows (4): alarms on the smoke; it stands still (5): missed.
  CHECK(run.global.tp == 2);
  CHECK(run.global.fn == 1);
  CHECK(run.global.fp == 0);
  CHECK(run.global.tn == 3 + 4);
  REQUIRE(run.sequences.size() == 2);
  const auto& s = run.sequences[0];
  CHECK(s.detected);
  CHECK(s.first_smoke_frame.value() == 3);
  CHECK(s.first_alarm_frame.value() == 3);
  CHECK(s.time_to_detection_s.value() == 0.0);
  CHECK(s.farthest_detected_m.value() == 1500.0);
  CHECK_FALSE(run.sequences[1].smoke);
  CHECK(run.local_cd.size() == 3);  // the images with smoke
  CHECK(run.local_fa.size() == 10);
  CHECK(fs::exists(dir.path() / "report/floor-standard/smoke/frames.csv"));
  // The detection masks read back as 0/255 (1-bit PNG): the alarm of frame 3, none in frame 0.
  const cv::Mat1b alarm3 = cv::imread(
      (dir.path() / "report/floor-standard/smoke/masks/000003.png").string(), cv::IMREAD_GRAYSCALE);
  REQUIRE(alarm3.size() == cv::Size(64, 48));
  CHECK(cv::countNonZero(alarm3) > 0);
  CHECK(cv::countNonZero(alarm3 == 255) == cv::countNonZero(alarm3));
  const cv::Mat1b alarm0 = cv::imread(
      (dir.path() / "report/floor-standard/smoke/masks/000000.png").string(), cv::IMREAD_GRAYSCALE);
  CHECK(cv::countNonZero(alarm0) == 0);

  write_report({run}, dir.path() / "report");
  const auto summary = nlohmann::json::parse(std::ifstream(dir.path() / "report/summary.json"));
  CHECK(summary["schema"] == 1);
  const auto& r = summary["runs"][0];
  CHECK(r["global"]["tp"] == 2);
  CHECK(r["global"]["cd"].get<double>() == Approx(2.0 / 3));
  CHECK(r["sequences"]["with_smoke"] == 1);
  CHECK(r["sequences"]["detected"] == 1);
  CHECK(r["sequences"]["farthest_detected_m"] == 1500.0);
  CHECK(r["per_sequence"][0]["time_to_detection_s"] == 0.0);
  // By contrast: frame 3 (0.03) and 4 (0.25) detected, 5 (0.12) missed; an observer sees 4 and 5.
  const auto& bands = r["by_contrast"]["bands"];
  REQUIRE(bands.size() == 3);
  CHECK(bands[0]["contrast_min"] == 0.02);
  CHECK(bands[0]["contrast_max"] == 0.05);
  CHECK(bands[0]["cd"].get<double>() == 1.0);
  CHECK(bands[1]["contrast_min"] == 0.1);
  CHECK(bands[1]["detected_frames"] == 0);
  CHECK(bands[2]["contrast_min"] == 0.2);
  CHECK(bands[2]["contrast_max"].is_null());
  CHECK(bands[2]["smoke_frames"] == 1);
  const auto& seen = r["by_contrast"]["seen_by_observer"];
  CHECK(seen["smoke_frames"] == 2);
  CHECK(seen["detected_frames"] == 1);
  CHECK(seen["cd"].get<double>() == 0.5);
  for (const char* png : {"observer_cd.png", "observer_fa.png", "observer_mcc.png"})
    CHECK(fs::file_size(dir.path() / "report" / png) > 1000);
  std::ifstream tables(dir.path() / "report/tables.md");
  const std::string text((std::istreambuf_iterator<char>(tables)), {});
  CHECK_THAT(text, Catch::Contains("| floor - standard | 1 | 0 | 1500 |"));
  CHECK_THAT(text, Catch::Contains("| floor - standard | 0.1-0.2 | 1 | 0 | 0.000 |"));
  CHECK_THAT(text, Catch::Contains("| floor - standard | 0.2 and more | 1 | 1 | 1.000 |"));
}

TEST_CASE("the report scores the mast-shake compensation against the manifest's true shake",
          "[runner]") {
  // Shakes of up to 1 px each way, a new one every frame (the simulator's, docs/SIMULATOR.md),
  // and a still camera. Method 3 standard: its stabiliser aligns every frame with the first from
  // the frame it has told a shake from a drift (two steps, frame 2) on; frame 1 stays off.
  vigil::test::TempDir dir;
  const std::vector<cv::Point2d> shakes = {{0.2, -0.3}, {-0.6, 0.5},  {0.9, 0.1},  {-0.4, -0.8},
                                           {0.7, 0.6},  {-0.9, -0.2}, {0.3, 0.9},  {-0.2, -0.7},
                                           {0.8, -0.4}, {-0.7, 0.3},  {0.1, -0.9}, {0.6, 0.8}};
  const std::vector<Dataset> data = {
      shaken_sequence(dir.path() / "shaken", "shaken", shakes),
      shaken_sequence(dir.path() / "still", "still", std::vector<cv::Point2d>(6, {0.4, -0.2}))};
  const auto run_with = [&](bool stabilise) {
    vigil::detect::DetectorConfig config;
    config.method = vigil::detect::Method::m3;
    config.variant = vigil::detect::Variant::standard;
    config.stabiliser.enabled = stabilise;
    RunOptions options;
    options.report_dir = dir.path() / "report";
    return run_evaluation(
        data, "m3", stabilise ? "standard" : "unstabilised",
        [&](const Dataset&) { return vigil::detect::make_detector(config, {}); }, options);
  };
  // The true shift of each frame from the first, which an unstabilised detector reads as it is.
  std::size_t off_unstabilised = 0;
  double residual_unstabilised_px = 0;
  for (const cv::Point2d s : shakes) {
    off_unstabilised += cv::norm(s - shakes[0]) > kShakeOffPx;
    residual_unstabilised_px += cv::norm(s - shakes[0]) / double(shakes.size());
  }
  REQUIRE(off_unstabilised == 11);

  const RunOutcome stabilised = run_with(true), unstabilised = run_with(false);
  CHECK(unstabilised.sequences[0].frames[3].shake_residual_px.value() ==
        Approx(cv::norm(shakes[3] - shakes[0])));
  // frames.csv gives each frame's residual: frame 1, before the shake is told, keeps its shake.
  std::ifstream frames_csv(dir.path() / "report/m3-standard/shaken/frames.csv");
  std::string header, frame0, frame1;
  std::getline(frames_csv, header);
  std::getline(frames_csv, frame0);
  std::getline(frames_csv, frame1);
  CHECK_THAT(header, Catch::EndsWith(",shake_residual_px"));
  CHECK(std::stod(frame1.substr(frame1.rfind(',') + 1)) ==
        Approx(cv::norm(shakes[1] - shakes[0])).margin(1e-4));
  REQUIRE(stabilised.sequences.size() == 2);
  const ShakeOutcome& shaken = stabilised.sequences[0].shake.value();
  CHECK(shaken.shaken);
  CHECK(shaken.frames == 12);
  CHECK(shaken.compensated_frames == 10);  // frames 2-11
  CHECK(shaken.frames_off == 1);           // frame 1
  CHECK(shaken.residual_sum_px / 12 < cv::norm(shakes[1] - shakes[0]) / 12 + 0.05);
  const ShakeOutcome& still = stabilised.sequences[1].shake.value();
  CHECK_FALSE(still.shaken);
  CHECK(still.compensated_frames == 0);
  CHECK(still.frames_off == 0);
  const ShakeOutcome& raw = unstabilised.sequences[0].shake.value();
  CHECK(raw.compensated_frames == 0);
  CHECK(raw.frames_off == off_unstabilised);
  CHECK(raw.residual_sum_px / 12 == Approx(residual_unstabilised_px));

  write_report({stabilised, unstabilised}, dir.path() / "report");
  const auto summary = nlohmann::json::parse(std::ifstream(dir.path() / "report/summary.json"));
  const auto& block = summary["runs"][0]["stabiliser"];
  CHECK(block["shaken"]["sequences"] == 1);
  CHECK(block["shaken"]["frames_off"] == 1);
  CHECK(block["still"]["sequences"] == 1);
  CHECK(block["still"]["frames"] == 6);
  CHECK(summary["runs"][1]["stabiliser"]["shaken"]["frames_off"] == 11);
  CHECK(summary["runs"][0]["per_sequence"][0]["stabiliser"]["compensated_frames"] == 10);
  std::ifstream tables(dir.path() / "report/tables.md");
  const std::string text((std::istreambuf_iterator<char>(tables)), {});
  CHECK_THAT(text, Catch::Contains("| m3 - unstabilised | 1 | 11 of 12 | 0 |"));
  // Sequences without shake in their manifest have none to score.
  const RunOutcome floor_run = run_evaluation({smoke_sequence(dir.path() / "plain")}, "floor",
                                              "standard", floor_factory(), {});
  CHECK_FALSE(floor_run.sequences[0].shake.has_value());
}

TEST_CASE("the report places the alarms and bands the sequences by distance", "[runner]") {
  vigil::test::TempDir dir;
  const DetectorFactory placed = [](const Dataset&) { return std::make_unique<PlacedAlarms>(); };
  const RunOutcome run =
      run_evaluation({smoke_sequence(dir.path() / "s", false)}, "placed", "standard", placed, {});
  REQUIRE(run.sequences.size() == 1);
  const auto& s = run.sequences[0];
  // The sources at 1000, 1500 and 2000 m against 1100 m: only the alarm on the smoke counts.
  REQUIRE(s.placement_errors.size() == 3);
  CHECK(s.placement_errors[0] == Approx(0.1));
  CHECK(s.placement_errors[1] == Approx(400.0 / 1500));
  CHECK(s.placement_errors[2] == Approx(900.0 / 2000));
  CHECK(s.source_distance_m.value() == 1000);
  CHECK(s.smoke_frames == 3);
  CHECK(s.detected_frames == 3);
  write_report({run}, dir.path() / "report");
  const auto summary = nlohmann::json::parse(std::ifstream(dir.path() / "report/summary.json"));
  const auto& r = summary["runs"][0];
  CHECK(r["placement"]["alarm_regions"] == 3);
  CHECK(r["placement"]["median_relative_error"].get<double>() == Approx(400.0 / 1500));
  CHECK(r["placement"]["within_25_percent"].get<double>() == Approx(1.0 / 3));
  REQUIRE(r["by_distance"].size() == 1);
  CHECK(r["by_distance"][0]["band"] == "0-2 km");
  CHECK(r["by_distance"][0]["detected"] == 1);
  CHECK(r["by_distance"][0]["cd"].get<double>() == 1.0);
  // No contrast known: one band of unknown contrast, no observer's cd.
  REQUIRE(r["by_contrast"]["bands"].size() == 1);
  CHECK(r["by_contrast"]["bands"][0]["contrast_min"].is_null());
  CHECK(r["by_contrast"]["bands"][0]["smoke_frames"] == 3);
  CHECK(r["by_contrast"]["seen_by_observer"].is_null());
  std::ifstream tables(dir.path() / "report/tables.md");
  const std::string text((std::istreambuf_iterator<char>(tables)), {});
  CHECK_THAT(text, Catch::Contains("| placed - standard | 0-2 km | 1 | 1 | 1.000 |"));
  CHECK_THAT(text, Catch::Contains("| placed - standard | 3 | 0.267 | 0.333 |"));
}

namespace {

// The rows of a CSV file, each split at its commas (the header first).
std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells(1);
    for (char ch : line)
      if (ch == ',')
        cells.emplace_back();
      else
        cells.back() += ch;
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST_CASE("the region trace lists every region with its stages and its share of the smoke",
          "[runner]") {
  vigil::test::TempDir dir;
  const DetectorFactory placed = [](const Dataset&) { return std::make_unique<PlacedAlarms>(); };
  RunOptions options;
  options.report_dir = dir.path() / "report";
  options.region_trace = true;
  run_evaluation({smoke_sequence(dir.path() / "s"), quiet_sequence(dir.path() / "q")}, "placed",
                 "standard", placed, options);
  const auto rows = csv_rows(dir.path() / "report/placed-standard/smoke/regions.csv");
  REQUIRE(rows.size() == 1 + 3 * 3);  // the header, then 3 regions in each of frames 3-5
  CHECK(rows[0][0] == "frame");
  CHECK(rows[0][8] == "on_smoke_px");
  CHECK(rows[0][10] == "stages");
  for (std::size_t i = 1; i < rows.size(); ++i)
    REQUIRE(rows[i].size() == rows[0].size());
  // Frame 3, the blob of radius 5 at (32, 24), dilated by 5 px: the alarm on it lies wholly on the
  // smoke (25 px), the region beside it too (16 px), the alarm in the corner not at all.
  CHECK(rows[1][0] == "3");
  CHECK(rows[1][7] == "25");
  CHECK(rows[1][8] == "25");
  CHECK(rows[1][9] == "1");
  CHECK(rows[1][10] == "motion|fri");
  CHECK(rows[2][8] == "16");
  CHECK(rows[2][9] == "0");
  CHECK(rows[2][10].empty());
  CHECK(rows[3][3] == "0");  // x of the corner alarm
  CHECK(rows[3][8] == "0");
  CHECK(rows[3][9] == "1");
  CHECK(std::stod(rows[1][13]) == 1100);  // ground_distance_m
  // The quiet sequence has no mask and no smoke: its regions lie on no smoke.
  const auto quiet = csv_rows(dir.path() / "report/placed-standard/quiet/regions.csv");
  REQUIRE(quiet.size() == 1 + 3);
  CHECK(quiet[1][8] == "0");
  // Without the option no trace is written.
  RunOptions plain;
  plain.report_dir = dir.path() / "plain";
  run_evaluation({smoke_sequence(dir.path() / "s")}, "placed", "standard", placed, plain);
  CHECK(fs::exists(dir.path() / "plain/placed-standard/smoke/frames.csv"));
  CHECK_FALSE(fs::exists(dir.path() / "plain/placed-standard/smoke/regions.csv"));
}

TEST_CASE("stage names follow the bits and name the unknown ones by number", "[runner]") {
  namespace stage = vigil::detect::stage;
  CHECK(vigil::detect::stage_names(0).empty());
  CHECK(vigil::detect::stage_names(stage::motion | stage::dynamics | stage::confirmed) ==
        "motion|dynamics|confirmed");
  CHECK(vigil::detect::stage_names(stage::min_area | (1u << 12)) == "bit12|min_area");
}

TEST_CASE("a report without images with smoke still draws its graphs", "[runner]") {
  vigil::test::TempDir dir;
  const RunOutcome run =
      run_evaluation({quiet_sequence(dir.path() / "q")}, "floor", "standard", floor_factory(), {});
  CHECK(run.local_cd.empty());
  write_report({run}, dir.path() / "report");
  CHECK(fs::file_size(dir.path() / "report/observer_cd.png") > 1000);
  CHECK(fs::file_size(dir.path() / "report/observer_fa.png") > 1000);
}

TEST_CASE("vigil dataset import and vigil eval with the floor", "[eval][cli]") {
  vigil::test::TempDir dir;
  const Dataset s = smoke_sequence(dir.path() / "suite/s");
  quiet_sequence(dir.path() / "suite/q");
  const std::string vigil = VIGIL_BINARY;
  const auto import = vigil::test::run_command(
      vigil + " dataset import --frames " + (dir.path() / "suite/s/frames").string() + " --masks " +
      (dir.path() / "suite/s/masks").string() + " --fps 1 --out " +
      (dir.path() / "imported").string());
  INFO(import.output);
  REQUIRE(import.exit_code == 0);
  CHECK_THAT(import.output, Catch::Contains("6 frames at 1 fps, 3 with smoke"));
  const auto run = vigil::test::run_command(
      vigil + " eval --dataset " + (dir.path() / "suite").string() +
      " --method floor --variant standard --out " + (dir.path() / "r").string());
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("floor standard: cd 0.667 fa 0.000"));
  CHECK(fs::exists(dir.path() / "r/summary.json"));
  CHECK(fs::exists(dir.path() / "r/floor-standard/smoke/frames.csv"));
  CHECK_FALSE(fs::exists(dir.path() / "r/floor-standard/smoke/regions.csv"));
  const auto traced = vigil::test::run_command(
      vigil + " eval --dataset " + (dir.path() / "suite").string() +
      " --method floor --variant standard --trace-regions --out " + (dir.path() / "rt").string());
  REQUIRE(traced.exit_code == 0);
  // The floor's alarms on the blob of frames 3 and 4 (it stands still in frame 5).
  const auto regions = csv_rows(dir.path() / "rt/floor-standard/smoke/regions.csv");
  REQUIRE(regions.size() >= 3);
  CHECK(regions[1][0] == "3");
  CHECK(regions[1][9] == "1");
  CHECK(std::stoi(regions[1][8]) > 0);
  const auto m1 =
      vigil::test::run_command(vigil + " eval --dataset " + (dir.path() / "suite").string() +
                               " --method m1 --out " + (dir.path() / "r2").string());
  // No maps for the adaptive variant: refused before any frame, naming the sequence.
  CHECK(m1.exit_code != 0);
  CHECK_THAT(m1.output, Catch::Contains("suite/q/manifest.json") &&
                            Catch::Contains("the adaptive variant needs the preset's maps"));
  CHECK_THAT(m1.output, !Catch::Contains("m1 standard:"));
  const auto standard = vigil::test::run_command(
      vigil + " eval --dataset " + (dir.path() / "suite").string() +
      " --method all --variant standard --out " + (dir.path() / "r4").string());
  INFO(standard.output);
  CHECK(standard.exit_code == 0);
  CHECK_THAT(standard.output, Catch::Contains("m1 standard: cd") &&
                                  Catch::Contains("m2 standard: cd") &&
                                  Catch::Contains("m3 standard: cd"));
  const auto bad_set = vigil::test::run_command(
      vigil + " eval --dataset " + (dir.path() / "suite").string() +
      " --method m2 --variant standard --set bin_px --out " + (dir.path() / "r5").string());
  CHECK_THAT(bad_set.output, Catch::Contains("--set must be NAME=NUMBER, not 'bin_px'"));
  const auto unknown_set = vigil::test::run_command(
      vigil + " eval --dataset " + (dir.path() / "suite").string() +
      " --method m2 --variant standard --set nope=1 --out " + (dir.path() / "r5").string());
  CHECK_THAT(unknown_set.output, Catch::Contains("unknown parameter 'nope'"));
  const auto unknown_adapt = vigil::test::run_command(
      vigil + " eval --dataset " + (dir.path() / "suite").string() +
      " --method m3 --variant standard --adapt far_box=19 --out " + (dir.path() / "r5").string());
  CHECK(unknown_adapt.exit_code != 0);
  CHECK_THAT(unknown_adapt.output, Catch::Contains("--adapt: unknown parameter 'far_box'") &&
                                       Catch::Contains("far_thin_box_px"));
  const auto bad_adapt = vigil::test::run_command(
      vigil + " eval --dataset " + (dir.path() / "suite").string() +
      " --method m3 --variant standard --adapt fri_min=low --out " + (dir.path() / "r5").string());
  CHECK_THAT(bad_adapt.output, Catch::Contains("--adapt must be NAME=NUMBER, not 'fri_min=low'"));
  const auto bad =
      vigil::test::run_command(vigil + " eval --dataset " + (dir.path() / "nothing").string() +
                               " --method floor --out " + (dir.path() / "r3").string());
  CHECK(bad.exit_code != 0);
}

TEST_CASE("vigil eval pools suites whose sequences share ids", "[eval][cli]") {
  vigil::test::TempDir dir;
  smoke_sequence(dir.path() / "seed1/s");
  quiet_sequence(dir.path() / "seed1/q");
  smoke_sequence(dir.path() / "seed2/s");
  const std::string vigil = VIGIL_BINARY;
  const std::string eval = vigil + " eval --method floor --variant standard";
  const auto pooled = vigil::test::run_command(
      eval + " --dataset " + (dir.path() / "seed1").string() + " --dataset " +
      (dir.path() / "seed2/").string() + " --out " + (dir.path() / "r").string());
  INFO(pooled.output);
  REQUIRE(pooled.exit_code == 0);
  // Both smoke sequences are counted (6 + 4 + 6 frames), each in a folder of its own.
  CHECK_THAT(pooled.output, Catch::Contains("2/2 smoke sequences; 16 frames"));
  CHECK(fs::exists(dir.path() / "r/floor-standard/seed1/smoke/frames.csv"));
  CHECK(fs::exists(dir.path() / "r/floor-standard/seed2/smoke/frames.csv"));
  // The same suite twice cannot be told apart: refused, naming both manifests.
  const auto twice = vigil::test::run_command(
      eval + " --dataset " + (dir.path() / "seed1").string() + " --dataset " +
      (dir.path() / "seed1").string() + " --out " + (dir.path() / "r2").string());
  CHECK(twice.exit_code != 0);
  CHECK_THAT(twice.output, Catch::Contains("sequence 'seed1/quiet' is also") &&
                               Catch::Contains("seed1/q/manifest.json"));
}
