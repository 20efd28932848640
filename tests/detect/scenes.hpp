#pragma once
// Synthetic frames for the detector tests, built in code: a textured green background with a
// fixed seed, sensor noise per frame, and a semi-transparent grey plume.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vigil/detect/detector.hpp"

namespace vigil::test {

inline cv::Mat textured_background(cv::Size size, unsigned seed = 7) {
  cv::RNG rng(seed);
  cv::Mat1f grain(size.height / 4, size.width / 4);
  rng.fill(grain, cv::RNG::UNIFORM, -1, 1);
  cv::resize(grain, grain, size, 0, 0, cv::INTER_LINEAR);
  cv::Mat1f fine(size);  // per-pixel detail: leaves and rocks, what the wavelet bands see
  rng.fill(fine, cv::RNG::UNIFORM, -0.4, 0.4);
  cv::Mat bgr(size, CV_8UC3);
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) {
      const float g = grain(v, u) + fine(v, u);
      bgr.at<cv::Vec3b>(v, u) =
          cv::Vec3b(cv::saturate_cast<uchar>(50 + 25 * g), cv::saturate_cast<uchar>(110 + 40 * g),
                    cv::saturate_cast<uchar>(70 + 30 * g));
    }
  return bgr;
}

inline cv::Mat with_noise(const cv::Mat& bgr, int frame, double sigma = 1.5) {
  cv::RNG rng(1000 + unsigned(frame));
  cv::Mat noise(bgr.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  cv::Mat out;
  cv::add(bgr, noise, out, cv::noArray(), CV_8UC3);
  return out;
}

// A grey disc (of level `grey`) blended over the frame with the given opacity, its edge feathered
// over a few pixels as smoke's is.
inline cv::Mat with_plume(const cv::Mat& bgr, cv::Point centre, int radius_px, double opacity,
                          double grey = 185) {
  cv::Mat1f alpha(bgr.size(), 0.0f);
  cv::circle(alpha, centre, radius_px, float(opacity), cv::FILLED);
  cv::GaussianBlur(alpha, alpha, cv::Size(0, 0), 1.5);
  cv::Mat out = bgr.clone();
  for (int v = 0; v < bgr.rows; ++v)
    for (int u = 0; u < bgr.cols; ++u) {
      const float a = alpha(v, u);
      if (a < 0.02f) continue;
      auto& p = out.at<cv::Vec3b>(v, u);
      for (int k = 0; k < 3; ++k)
        p[k] = cv::saturate_cast<uchar>((1 - a) * p[k] + a * grey);
    }
  return out;
}

// Maps of a flat view: all terrain, distance growing left to right, uniform coverage and FRI.
inline detect::SceneMaps flat_maps(cv::Size size, double coverage_m2, double fri = 0.6,
                                   double near_m = 1000, double far_m = 10000) {
  detect::SceneMaps m;
  m.pixel_class = cv::Mat1b(size, 0);
  m.distance_m.create(size);
  for (int u = 0; u < size.width; ++u)
    m.distance_m.col(u).setTo(near_m + (far_m - near_m) * u / std::max(size.width - 1, 1));
  m.coverage_m2 = cv::Mat1f(size, float(coverage_m2));
  m.fri = cv::Mat1f(size, float(fri));
  m.lat_deg = cv::Mat1d(size, 45.0);
  m.lon_deg = cv::Mat1d(size, 15.0);
  return m;
}

}  // namespace vigil::test
