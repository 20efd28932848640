#pragma once
// Frame-to-frame association of candidate regions, with the short history the temporal rules
// need (growth rate, persistence, Method 3's dynamics).

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

namespace vigil::detect {

struct Observation {
  double t_s = 0;
  int pixel_count = 0;
  // The coverage the growth rule reads the region's area at (growth_coverage); inf without maps.
  double growth_coverage_m2 = INFINITY;
  double centroid_y = 0;
  cv::Rect bbox;
  int top_y() const { return bbox.y; }
  // The share of its box the region's pixels fill.
  double fill() const { return double(pixel_count) / std::max(bbox.area(), 1); }
  int bottom_y() const { return bbox.y + bbox.height - 1; }  // the region's lowest row
  // The same outline to the pixel: box and pixel count (what still_run and returned compare).
  bool same_outline(const Observation& o) const {
    return pixel_count == o.pixel_count && bbox == o.bbox;
  }
};

struct Track {
  int id = 0;
  cv::Rect bbox;
  int misses = 0;  // consecutive frames without a candidate
  int passes = 0;  // consecutive frames in which the region passed every test
  int fails = 0;   // consecutive frames in which it did not
  bool alarmed = false;
  // Frames in which the raised alarm has stood, this one excluded: 1 on the frame after it was
  // raised, 0 while there is none.
  int alarm_frames = 0;
  std::deque<Observation> history;  // oldest first, at most kHistory
  // The lowest of its regions' own ground points so far (placement.hpp).
  std::optional<cv::Point> lowest_ground_px;

  static constexpr std::size_t kHistory = 32;
  // The newest observation at least window_s older than t_s; nullptr when there is none.
  const Observation* before(double t_s, double window_s) const;
  void record(const Observation& o);
  // The unbroken run of newest observations with the newest one's box and pixel count: how many
  // (0 without history), and the seconds from the run's first to the newest (0 with one).
  struct StillRun {
    int observations = 0;
    double span_s = 0;
  };
  StillRun still_run() const;
  // Whether the newest observation repeats, to the pixel (box and pixel count), one of the
  // `window` before it from which a different one separates it: a region flipping between
  // shapes, as the edge of a lasting change does, while smoke does not come back to an outline.
  bool returned(std::size_t window) const;
};

class Tracker {
 public:
  explicit Tracker(int margin_px = 4, int max_misses = 2)
      : margin_px_(margin_px), max_misses_(max_misses) {}
  // One track per box, one box per track: the pairs of boxes grown by the margin, greatest
  // intersection over union first; the others start new tracks. Tracks without a box for more than
  // max_misses frames are forgotten. The pointers stay valid until the next call.
  std::vector<Track*> associate(const std::vector<cv::Rect>& boxes);

 private:
  int margin_px_, max_misses_;
  int next_id_ = 1;
  std::vector<std::unique_ptr<Track>> tracks_;
};

}  // namespace vigil::detect
