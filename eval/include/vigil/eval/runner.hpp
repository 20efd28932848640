#pragma once
// Runs a detector over datasets and scores it with the paper's measures (§6).

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vigil/detect/detector.hpp"
#include "vigil/eval/dataset.hpp"
#include "vigil/eval/measures.hpp"

namespace vigil::eval {

// A frame whose input, after the mast-shake compensation, still lies more than this from the
// sequence's first frame, px, is off (our choice: a quarter pixel moves a crisp edge of 40 grey
// per pixel by 10 grey, several times the suite's sensor noise, docs/DATASET.md).
inline constexpr double kShakeOffPx = 0.25;

struct FrameOutcome {
  std::size_t frame = 0;
  double t_s = 0;
  bool gt_smoke = false;
  bool alarm = false;                    // any alarm region in the frame
  bool overlap = false;                  // an alarm region overlaps the (dilated) ground truth
  std::optional<double> smoke_contrast;  // the dataset's, where known (smoke frames)
  Confusion local;                       // fuzzy pixel counts
  // Where the dataset gives the mast shake of this frame and the first: how far the detector's
  // input still lies from the first frame, px (|the frame's shake less the first frame's - the
  // shift the detector compensated|).
  std::optional<double> shake_residual_px;
};

// The mast-shake compensation against the true shake, over a sequence's frames that carry it.
struct ShakeOutcome {
  bool shaken = false;  // some frame's shake differs from the first frame's by over kShakeOffPx
  std::size_t frames = 0, compensated_frames = 0, frames_off = 0;  // off: kShakeOffPx
  double residual_sum_px = 0;
  // Pools another sequence's counts into these (shaken: either).
  ShakeOutcome& operator+=(const ShakeOutcome& other) {
    shaken = shaken || other.shaken;
    frames += other.frames;
    compensated_frames += other.compensated_frames;
    frames_off += other.frames_off;
    residual_sum_px += other.residual_sum_px;
    return *this;
  }
};

struct SequenceOutcome {
  std::string id;
  bool smoke = false;                                               // has smoke in any frame
  bool detected = false;                                            // a true-positive frame
  std::optional<std::size_t> first_smoke_frame, first_alarm_frame;  // first alarm on the smoke
  std::optional<double> time_to_detection_s;
  std::optional<double> farthest_detected_m;
  std::size_t misplaced_alarms = 0;  // smoke frames whose alarms all miss the smoke
  std::size_t smoke_frames = 0, detected_frames = 0;  // the sequence's TP + FN and TP
  std::optional<double> source_distance_m;  // the plume's: the first smoke frame's that has one
  // For each alarm region on the smoke with a ground point: |its ground point's distance - the
  // source's| / the source's (where the alarm tells operators the smoke rises).
  std::vector<double> placement_errors;
  std::vector<FrameOutcome> frames;
  std::optional<ShakeOutcome> shake;  // none when the frames carry no shake
};

struct RunOutcome {
  std::string method, variant;
  Confusion global;
  std::vector<SequenceOutcome> sequences;
  // Per-image local measures, for the means and the observer quality graphs: cd over images with
  // smoke, fa and MCC over all images.
  std::vector<double> local_cd, local_fa, local_mcc;
  // Wall time in the detector and in all (reading, scoring, writing included), seconds.
  double detector_s = 0, total_s = 0;
  std::size_t frames = 0;
  // The detector as run, by name, for the report (what reproduces the run): the method's base
  // parameters, and for an adaptive run the adaptations switched on and their parameters.
  std::vector<std::pair<std::string, double>> method_parameters, adaptation_parameters;
  std::vector<std::string> adaptations;
};

struct RunOptions {
  int truth_dilation_px = 5;  // an alarm touching the smoke within 5 px counts (issue #4)
  // Where to write <method>-<variant>/<sequence>/frames.csv and the detection masks; none =
  // nowhere.
  std::optional<std::filesystem::path> report_dir;
  // Also write <method>-<variant>/<sequence>/regions.csv there: every region the detector returned
  // in every frame, with the stages it passed and how much of it lies on the smoke (what a
  // researcher reads to see which clue held an alarm back).
  bool region_trace = false;
};

using DetectorFactory = std::function<std::unique_ptr<detect::Detector>(const Dataset&)>;

// Throws DatasetError when a frame or mask cannot be read or differs in size.
RunOutcome run_evaluation(const std::vector<Dataset>& datasets, const std::string& method,
                          const std::string& variant, const DetectorFactory& make_detector,
                          const RunOptions& options);

// REPORT/summary.json, REPORT/tables.md (Table 1, Table 2, time to detection) and the observer
// quality graphs REPORT/observer_{cd,fa,mcc}.png (gnuplot).
void write_report(const std::vector<RunOutcome>& runs, const std::filesystem::path& report_dir);

}  // namespace vigil::eval
