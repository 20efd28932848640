#pragma once
// What the three methods share: frame checks, the adaptive variant's parameter maps and input
// blur, tracking, the §5 region rules and the confirmation over frames.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vigil/detect/adaptation.hpp"
#include "vigil/detect/image_ops.hpp"
#include "vigil/detect/methods.hpp"
#include "vigil/detect/tracker.hpp"

namespace vigil::detect {

struct FrameInput {
  const cv::Mat& bgr;
  const cv::Mat1b& luma;  // blurred by distance in the adaptive variant (Methods 1 and 3)
  const cv::Mat1b& chroma_saturation;  // half resolution (luma_and_chroma)
  double t_s;
  double dt_s;  // since the previous frame; 0 for the first
  double fps;   // estimated from the frame times
};

struct Verdict {
  std::uint32_t stages = 0;
  bool pass = false;  // the method's clues raise an alarm
  // ... and keep a raised one: the per-frame clues only, without the tests over time, which
  // verify a young plume before the alarm (empty: as pass).
  std::optional<bool> keep;
  // ... or keep it on less, where the adaptive variant's §5 rules still hold for the region: the
  // maps then vouch for what the weaker clues say (Method 1's keep_vote_min, Method 3's
  // keep_without_lift).
  bool keep_on_rules = false;
  // Before the alarm: a frame that does not pass holds the count of confirming frames instead
  // of resetting it, where the variant's rules hold (Method 1's hold_vote_min).
  bool hold = false;
  // ... or withdraw it at once: on the frame after it was raised the region shows what would
  // have kept it from being raised (Method 3: it froze or returned to an earlier outline).
  bool withdraw = false;
  double score = 0;
};

// A method's detector from its parameter struct (defaults, then the config's overrides by name),
// and the struct's parameters by name: what every method's factory does.
template <typename Method, typename Params>
std::unique_ptr<Detector> make_method(const DetectorConfig& config, const SceneMaps& maps) {
  Params p;
  p.table().apply(config.overrides);
  return std::make_unique<Method>(config, maps, p);
}

template <typename Params>
std::vector<std::pair<std::string, double>> parameters_of(
    const std::map<std::string, double>& overrides) {
  Params p;
  p.table().apply(overrides);
  return p.table().values();
}

class MethodBase : public Detector {
 public:
  std::string name() const final { return name_; }
  FrameResult process(const cv::Mat& bgr, double t_s) final;

 protected:
  // blur_allowed: false for Method 2 (§5: the blur is not applied to it, as in the paper).
  // cell_px: the side of the cells the method's regions are made of (Method 2's bins), px: how
  // far a region's outline moves in one step, and how far past a crest its cells reach.
  MethodBase(const DetectorConfig& config, const SceneMaps& maps, bool blur_allowed,
             int cell_px = 1);
  virtual std::vector<Candidate> find_candidates(const FrameInput& in) = 0;
  virtual Verdict judge(const Candidate& c, const Track& track, const FrameInput& in) = 0;
  // How many consecutive passing frames make an alarm.
  virtual int confirm_frames() const = 0;
  // From which of its frames a raised alarm is reported (1 = at once).
  virtual int report_from_frame(const Track&) const { return 1; }
  // Which planes the method reads (FrameInput leaves the others empty).
  virtual bool needs_luma() const { return true; }
  virtual bool needs_chroma() const { return false; }
  // How many of its cells smoke moves a region's outline by before the growth rule's lower side
  // releases a raised alarm held that still (AdaptationParams::still_outline_cells).
  virtual double still_outline_cells() const { return adaptation_params().still_outline_cells; }

  // The connected components of a method's foreground (candidates_of) of at least min_pixels
  // pixels; in the adaptive variant with the min-area rule also smaller ones, down to
  // AdaptationParams::candidate_floor_px, whose conservative area reaches the 30 m^2 (§5).
  std::vector<Candidate> candidates_from(const cv::Mat1b& foreground, int min_pixels,
                                         int merge_gap_px, ComponentScratch& scratch) const;

  bool adaptive() const { return adaptive_; }
  const SceneMaps& maps() const { return maps_; }
  const cv::Mat1f& threshold_scale() const { return parameter_maps_.threshold_scale; }
  const ParameterMaps& parameter_maps() const { return parameter_maps_; }
  const AdaptationParams& adaptation_params() const { return config_.adaptation_params; }

 private:
  void start(cv::Size frame_size);

  std::string name_;
  bool adaptive_, blur_allowed_;
  int cell_px_;
  DetectorConfig config_;
  SceneMaps maps_;
  ParameterMaps parameter_maps_;
  cv::Size frame_size_;
  Tracker tracker_;
  Stabiliser stabiliser_;
  cv::Mat stabilised_;
  cv::Mat1b luma_, chroma_, smoothed_, blurred_;
  ColourScratch scratch_;
  double last_t_s_ = 0, fps_ = 0;
  int frames_ = 0;
};

}  // namespace vigil::detect
