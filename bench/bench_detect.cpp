// Detector speed and memory at 1920x1080 on one core (issue #5 targets: <= 20 ms per frame for
// each method and variant, adaptive overhead <= 15 %, <= 64 MB per detector), against an OpenCV
// MOG2 + contours baseline measured in the same run.
//
// Frames are built in code: a textured landscape under a sky with drifting clouds, swaying
// near-field texture, sensor noise and a growing translucent plume, so every stage has work; the
// mast shakes by up to +-1 px, so the stabiliser measures and warps every frame (its worst case).
#include <malloc.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>

#include <cstdio>
#include <vector>

#include "bench_support.hpp"
#include "vigil/detect/methods.hpp"

namespace {

using namespace vigil;
const cv::Size kSize(1920, 1080);
constexpr int kHorizonRow = 380;

std::vector<cv::Mat> make_frames(int count) {
  cv::RNG rng(5);
  cv::Mat1f coarse(kSize.height / 8, kSize.width / 8), fine(kSize);
  rng.fill(coarse, cv::RNG::UNIFORM, -1, 1);
  cv::resize(coarse, coarse, kSize);
  rng.fill(fine, cv::RNG::UNIFORM, -0.4, 0.4);
  cv::Mat land(kSize, CV_8UC3);
  for (int v = 0; v < kSize.height; ++v)
    for (int u = 0; u < kSize.width; ++u) {
      const float g = coarse(v, u) + fine(v, u);
      land.at<cv::Vec3b>(v, u) =
          v < kHorizonRow ? cv::Vec3b(uchar(230 - v / 8), uchar(190 - v / 10), uchar(150 - v / 12))
                          : cv::Vec3b(cv::saturate_cast<uchar>(60 + 25 * g),
                                      cv::saturate_cast<uchar>(110 + 35 * g),
                                      cv::saturate_cast<uchar>(80 + 30 * g));
    }
  std::vector<cv::Mat> frames;
  for (int k = 0; k < count; ++k) {
    cv::Mat f = land.clone();
    // Clouds drifting in the sky.
    for (int c = 0; c < 6; ++c)
      cv::ellipse(f, cv::Point((200 + 300 * c + 3 * k) % kSize.width, 120 + 40 * (c % 3)),
                  cv::Size(90, 20), 0, 0, 360, cv::Scalar(245, 245, 245), cv::FILLED);
    // Near-field vegetation swaying by a pixel in the bottom band.
    const cv::Rect near(0, 900, kSize.width - 2, 180);
    land(near + cv::Point(k % 2, 0)).copyTo(f(near));
    // A translucent plume growing from the terrain.
    cv::Mat plume = f.clone();
    cv::ellipse(plume, cv::Point(1100, 520 - k), cv::Size(12 + k / 2, 20 + k), 0, 0, 360,
                cv::Scalar(190, 190, 190), cv::FILLED);
    cv::addWeighted(f, 0.5, plume, 0.5, 0, f);
    cv::Mat noise(kSize, CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 2);
    cv::add(f, noise, f, cv::noArray(), CV_8UC3);
    const cv::Matx23d shake(1, 0, rng.uniform(-1.0, 1.0), 0, 1, rng.uniform(-1.0, 1.0));
    cv::warpAffine(f, f, shake, kSize, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    frames.push_back(f);
  }
  return frames;
}

constexpr double kRadPerPixel = 0.0006;  // the view's angle per pixel (focal length 1667 px)

// Maps of the same view: sky above the horizon row, distance from 40 km at the horizon to 300 m
// at the bottom, coverage growing with distance squared, a uniform fire risk.
detect::SceneMaps make_maps() {
  detect::SceneMaps m;
  m.pixel_class = cv::Mat1b(kSize, 0);
  m.pixel_class.rowRange(0, kHorizonRow).setTo(1);
  m.distance_m = cv::Mat1f(kSize, NAN);
  m.coverage_m2 = cv::Mat1f(kSize, NAN);
  m.fri = cv::Mat1f(kSize, 0.5f);
  m.lat_deg = cv::Mat1d(kSize, 45.0);
  m.lon_deg = cv::Mat1d(kSize, 15.0);
  m.focal_length_px = 1.0 / kRadPerPixel;
  for (int v = kHorizonRow; v < kSize.height; ++v) {
    const double t = double(v - kHorizonRow) / (kSize.height - kHorizonRow);
    const double d = 40000.0 * std::pow(300.0 / 40000.0, t);
    const double pixel_m = d * kRadPerPixel;
    m.distance_m.row(v).setTo(d);
    m.coverage_m2.row(v).setTo(pixel_m * pixel_m);
  }
  return m;
}

std::size_t heap_in_use() {
  return mallinfo2().uordblks;
}

struct Figures {
  double ms_per_frame;
  double heap_mb;
};

template <typename Step>
Figures measure(const std::vector<cv::Mat>& frames, int warmup, Step&& step) {
  const std::size_t heap0 = heap_in_use();
  for (int k = 0; k < warmup; ++k)
    step(frames[std::size_t(k)], k);
  const double heap_mb = double(heap_in_use() - heap0) / 1e6;
  const auto t0 = bench::Clock::now();
  for (std::size_t k = std::size_t(warmup); k < frames.size(); ++k)
    step(frames[k], int(k));
  return {1000 * bench::seconds_since(t0) / double(frames.size() - std::size_t(warmup)), heap_mb};
}

}  // namespace

int main() {
  cv::setNumThreads(1);  // one core, as on the mast's per-preset budget
  const int frames_n = 70, warmup = 10;
  const auto frames = make_frames(frames_n);
  const auto maps = make_maps();

  // The baseline a user would otherwise pick: MOG2 background subtraction + external contours.
  double mog2_ms = 0;
  {
    auto mog2 = cv::createBackgroundSubtractorMOG2(500, 16, false);
    cv::Mat fg;
    std::size_t boxes = 0;
    const Figures f = measure(frames, warmup, [&](const cv::Mat& frame, int) {
      mog2->apply(frame, fg);
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(fg, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      for (const auto& c : contours)
        boxes += cv::boundingRect(c).area() >= 20;
    });
    mog2_ms = f.ms_per_frame;
    std::printf("baseline MOG2+contours: %.2f ms/frame, %.1f MB (%zu boxes)\n", f.ms_per_frame,
                f.heap_mb, boxes);
  }
  {
    // The stabiliser alone, as every method runs it first.
    detect::Stabiliser stabiliser;
    cv::Mat out;
    std::size_t warped = 0;
    const Figures f = measure(frames, warmup, [&](const cv::Mat& frame, int k) {
      warped += stabiliser.apply(frame, double(k), out).has_value();
    });
    std::printf("stabiliser: %.2f ms/frame, %.1f MB (%zu frames warped)\n", f.ms_per_frame,
                f.heap_mb, warped);
  }
  std::printf("%-6s %-9s %10s %12s %12s %9s %8s %9s\n", "method", "variant", "ms/frame", "vs MOG2",
              "vs standard", "heap MB", "alarms", "setup ms");
  for (auto method : {detect::Method::m1, detect::Method::m2, detect::Method::m3}) {
    double standard_ms = 0;
    for (auto variant : {detect::Variant::standard, detect::Variant::adaptive}) {
      detect::DetectorConfig config;
      config.method = method;
      config.variant = variant;
      std::size_t heap0 = heap_in_use();
      const auto setup_t0 = bench::Clock::now();
      auto detector = detect::make_detector(config, maps);  // maps prepared once per preset
      const double setup_ms = 1e3 * bench::seconds_since(setup_t0);
      const double setup_mb = double(heap_in_use() - heap0) / 1e6;
      std::size_t alarms = 0;
      const Figures f = measure(frames, warmup, [&](const cv::Mat& frame, int k) {
        for (const auto& r : detector->process(frame, double(k)).regions)
          alarms += r.alarm;
      });
      if (variant == detect::Variant::standard) standard_ms = f.ms_per_frame;
      std::printf("%-6s %-9s %10.2f %11.2fx %11.1f%% %9.1f %8zu %9.1f\n", detect::to_string(method),
                  detect::to_string(variant), f.ms_per_frame, f.ms_per_frame / mog2_ms,
                  100.0 * (f.ms_per_frame / standard_ms - 1.0), setup_mb + f.heap_mb, alarms,
                  setup_ms);
    }
  }
  return 0;
}
