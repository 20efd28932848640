#pragma once
// The detector interface every smoke detection method implements (the paper's three methods:
// methods.hpp). Pure: frames and maps in, regions out; no files, clocks or sockets.

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vigil::detect {

// The values of SceneMaps::pixel_class (maps::PixelClass).
namespace pixel_class {
inline constexpr std::uint8_t terrain = 0, sky = 1, beyond = 2, water = 3;
}  // namespace pixel_class
// Whether a pixel of class c shows ground (a ground point: terrain or water).
inline bool has_ground(std::uint8_t c) {
  return c == pixel_class::terrain || c == pixel_class::water;
}

// Per-pixel maps of the preset the frames come from (all optional: empty Mats when unknown).
struct SceneMaps {
  cv::Mat1b pixel_class;  // a pixel_class:: value per pixel
  cv::Mat1f distance_m;   // NaN without ground point
  cv::Mat1f coverage_m2;  // m^2 per pixel, NaN without ground point
  cv::Mat1f fri;          // fire risk index 0..1, NaN without ground point
  cv::Mat1d lat_deg, lon_deg;
  // The preset's horizontal focal length, px (0 = unknown): how many pixels a metre spans at a
  // distance, for the distance blur (adaptation.hpp).
  double focal_length_px = 0;
  bool empty() const { return pixel_class.empty(); }
};

struct Region {
  int track_id = 0;
  cv::Rect bbox;
  cv::Mat1b mask;  // bbox-sized, 255 inside the region
  int pixel_count = 0;
  double area_min_m2 = 0;  // the paper's min coverage x pixel count (§5)
  double area_sum_m2 = 0;  // sum of the pixels' coverages
  double distance_min_m = 0, distance_median_m = 0;
  // Its pixels that show ground (terrain or water; the rest are sky or beyond the DEM), and of
  // those the ones on water.
  int ground_pixel_count = 0, water_pixel_count = 0;
  // Where the smoke rises: the region's lowest ground pixel, corrected for plumes seen in pieces,
  // bases faded into the background and fires on a shore (place_ground_points, placement.hpp).
  // Image position, its distance from the camera and its latitude / longitude; empty for an
  // all-sky region.
  std::optional<cv::Point> ground_px;
  double ground_distance_m = 0;
  std::optional<double> lat_deg, lon_deg;
  double mean_fri = 0;  // mean FRI of the region's ground pixels (the paper's §5 measure)
  // The highest FRI on the ground at the region's foot (its columns' lowest pixels and the two
  // below), where the smoke rises: the pixels above show the terrain behind the plume, not the
  // ground that burns. The FRI rule judges this (adaptation.hpp).
  double foot_fri = 0;
  // The smallest coverage of the ground at the same foot pixels, m^2 (infinite when none shows
  // ground): the nearest the smoke may stand. A plume rising from a crest shows none of it, its
  // foot one pixel above on the land behind; the growth rule reads it (growth_coverage).
  double foot_coverage_m2 = INFINITY;
  bool foot_on_land = false;  // whether those foot pixels include terrain (not only water)
  double score = 0;
  std::uint32_t stages_passed = 0;  // bit per stage of the method
  bool alarm = false;
};

struct FrameResult {
  std::vector<Region> regions;
  // The shift the mast-shake compensation took out of the frame before the method read it, px
  // (Stabiliser::apply: the frame's content at x was at x - shift in the preset's first view);
  // zero when the frame was read as it came.
  cv::Point2d compensated_shift_px;
};

class Detector {
 public:
  virtual ~Detector() = default;
  virtual std::string name() const = 0;
  // One frame (8-bit BGR) at time t_s; frames come in time order.
  virtual FrameResult process(const cv::Mat& bgr, double t_s) = 0;
};

// The alarm regions of a frame as one full-size mask (255 inside an alarm region).
cv::Mat1b alarm_mask(const FrameResult& result, cv::Size size);

// A trivial frame-difference detector: the evaluation harness's test fixture and the floor any
// real method must beat. Not one of the paper's methods.
class FrameDifferenceFloor : public Detector {
 public:
  explicit FrameDifferenceFloor(double threshold_grey = 12.0, int min_pixels = 20)
      : threshold_grey_(threshold_grey), min_pixels_(min_pixels) {}
  std::string name() const override { return "floor"; }
  FrameResult process(const cv::Mat& bgr, double t_s) override;

 private:
  double threshold_grey_;
  int min_pixels_;
  cv::Mat1b previous_;
};

}  // namespace vigil::detect
