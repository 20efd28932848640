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
  // The box the next frame's regions are matched against: the newest region's, but for up to
  // max_misses frames in a row in which the track's region was merged into a much larger one.
  cv::Rect bbox;
  int merged_frames = 0;  // consecutive frames in which the region was such a merge
  int misses = 0;         // consecutive frames without a candidate
  int passes = 0;         // consecutive frames in which the region passed every test
  int fails = 0;          // consecutive frames in which it did not
  bool alarmed = false;
  // Frames in which the raised alarm has stood, this one excluded: 1 on the frame after it was
  // raised, 0 while there is none.
  int alarm_frames = 0;
  bool raised_before = false;       // whether its alarm has stood in a frame before this one
  std::deque<Observation> history;  // oldest first, at most kHistory
  // The largest conservative area its regions have measured so far, m^2 (the min-area rule,
  // AdaptationParams::min_area_of_track).
  double largest_area_m2 = 0;
  // The lowest of its regions' own ground points so far (placement.hpp).
  std::optional<cv::Point> lowest_ground_px;
  // Where the region of the raised alarm last stood on land (its foot touched terrain, not
  // water): the box's lowest row and columns, and the foot's FRI then. Empty while no alarm is
  // raised (MethodBase::process resets it), so standing on it implies a raised alarm. A plume's
  // base fades into the background as it lasts, so its segmented foot lifts off the ground it rises
  // from, onto the lake or valley seen behind it.
  struct Foot {
    int bottom_y = 0, left_x = 0, right_x = 0;
    double fri = 0;
    int frames = 0;  // the raised alarm's frames with its foot on land so far
  };
  std::optional<Foot> kept_foot;
  // Whether a box stands on the kept foot: the alarm's region stood on land in kKeptFootFrames
  // frames or more, and the box shares a column with the last of them and its lowest row is at
  // most kKeptFootRisePx above it (a region whose foot lifted off the land, but no farther).
  bool stands_on_kept_foot(const cv::Rect& box) const;
  // Notes the frame's region of a raised alarm (Track::kept_foot), with its foot on land or not.
  void keep_foot(const cv::Rect& box, bool foot_on_land, double foot_fri);
  // The frames, alarmed or not, in which the track's region stood on burnable land (its foot on
  // terrain whose risk passes the FRI rule), and that foot's risk the last time. A plume rises
  // from its source for many seconds before the wind carries its visible part over a lake; a
  // glint on a shore touches the land for a frame or two.
  int land_frames = 0;
  double land_fri = 0;
  // Notes a frame in which the track's region stood on burnable land, its foot's risk foot_fri.
  void stood_on_land(double foot_fri);
  // The risk of the land that a box of this track, off the land, still counts as standing on:
  // the kept foot's when the box stands on it and that risk is at least min_fri; else, once the
  // track has stood on burnable land in kSettledLandFrames frames, that land's last risk; else
  // none.
  std::optional<double> kept_land_risk(const cv::Rect& box, double min_fri) const;
  // A track started by a region split off this parent's region takes the parent's ground: its
  // frames on land, that land's risk and its lowest ground point (our choice). A plume that the
  // wind tears in two over a lake is one plume: the drifted part rises from the source the
  // parent's base stood on, and its area grows at the coverage there, not at the lake's seen
  // behind it kilometres away (seed 1's smoke00, 1.0 km, in front of a lake at 6.7 km;
  // docs/EVALUATION.md, the thirty-first pass). Alarm state and history are its own.
  void descend_from(const Track& parent);

  static constexpr std::size_t kHistory = 32;
  // The newest observation at least window_s older than t_s; nullptr when there is none.
  const Observation* before(double t_s, double window_s) const;
  void record(const Observation& o);
  // The unbroken run of newest observations with the newest one's box and pixel count: how many
  // (0 without history), and the seconds from the run's first to the newest (0 with one).
  // Counted as observations are recorded, not over the history: the growth rule's lower side
  // waits longer than kHistory observations beyond 2.8 km (8 px take smoke 156 s at 13.9 km),
  // and read from the history the run would never be longer than it.
  struct StillRun {
    int observations = 0;
    double span_s = 0;
  };
  StillRun still_run() const;
  // Whether the newest observation repeats, to the pixel (box and pixel count), one of the
  // `window` before it from which a different one separates it: a region flipping between
  // shapes, as the edge of a lasting change does, while smoke does not come back to an outline.
  bool returned(std::size_t window) const;

 private:
  int still_observations_ = 0;
  double still_since_t_s_ = 0;  // when the newest outline was first seen
};

// The IoU (of the boxes grown by the margin) below which a box that continues a track is taken for
// the track's region merged into a larger one, and the track keeps its box (Track::bbox). Our
// choice: the frame-wide bands that swallow seed 1's smoke14 overlap its box by 0.004-0.034, while
// 99.5 % of the plume regions of seeds 1-4 overlap their last frame's by 0.42 or more (Method 3
// adaptive). 0.02-0.2 tie in the sweep (Method 3 standard, seeds 1-4, before the same pass's
// colour spread: MCC 0.713 against 0.711 without, docs/EVALUATION.md); 0.05 is a box twenty
// times the track's.
inline constexpr double kMergeIou = 0.05;

// How far, px, the foot of a raised alarm's region may lift above where it last stood on land and
// the region still count as standing there (Track::kept_foot). Our choice: seed 2's smoke04, a
// ridge fire at 7.3 km seen against the lake behind the crest, lifts 2 px off it 7 frames after its
// alarm and stays there for 51 frames (docs/EVALUATION.md). 2, 4 and 8 px give the same figures
// on seeds 1-4 (Method 3 adaptive).
inline constexpr int kKeptFootRisePx = 4;
// The raised alarm's frames on land before its foot is kept. Our choice: a glint that raised an
// alarm on a shore lifts off it the next frame, while smoke04's region stood on the crest for the
// 7 frames after its alarm. Seeds 1-4, Method 3 adaptive: at 1 frame 12 false-alarm frames
// instead of 4 (glints on seed 1's clear22 and seed 2's clear19); 3 and 6 the same figures.
inline constexpr int kKeptFootFrames = 3;
// The frames on burnable land after which a track keeps that land's risk wherever its region
// goes, alarmed or not (Track::land_frames): the FRI rule reads it, and Method 3's water and sky
// contexts count the region as standing on land. Our choice: seed 1's smoke10, a shore fire at
// 7.4 km whose plume the wind carries over the lake behind the shore, stands on the shore for 48
// frames before its visible part drifts off it, while of the glint tracks of seeds 1-4 that pass
// every other test off a shore none stood on it for more than 9 (Method 1 and 3 adaptive). Seeds
// 1-4, adaptive, the FRI rule's part: at 10 and 20 frames Method 1 finds smoke10 (36 -> 37
// sequences) and no other figure of any method moves; at 3 and 5 Method 3 gains a false-alarm
// frame. At 20 with the context's part too, Method 3's results are the same on every sequence of
// seeds 1-8 (docs/EVALUATION.md, the twenty-ninth pass). 20, twice the longest glint. Frames, as
// kKeptFootFrames: 20 s at the suite's 1 fps.
inline constexpr int kSettledLandFrames = 20;

class Tracker {
 public:
  explicit Tracker(int margin_px = 4, int max_misses = 2, double merge_iou = kMergeIou)
      : margin_px_(margin_px), max_misses_(max_misses), merge_iou_(merge_iou) {}
  // One track per box, one box per track: the pairs of boxes grown by the margin, greatest
  // intersection over union first; the others start new tracks, each descending from the track
  // it overlaps most if it overlaps one (Track::descend_from). Tracks without a box for more than
  // max_misses frames are forgotten. A box that continues its track by an IoU below merge_iou
  // leaves the track's box as it was (Track::bbox). The pointers stay valid until the next call.
  std::vector<Track*> associate(const std::vector<cv::Rect>& boxes);

 private:
  int margin_px_, max_misses_;
  double merge_iou_;
  int next_id_ = 1;
  std::vector<std::unique_ptr<Track>> tracks_;
};

}  // namespace vigil::detect
