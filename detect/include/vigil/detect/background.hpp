#pragma once
// The hybrid background of Collins et al. (VSAM, CMU-RI-TR-00-12) with its adaptive per-pixel
// threshold, as Method 1 (Töreyin 2005, step 1) and Method 3 (slow motion) use it.
// ALGORITHMS.md A.1:
//   moving     <=> |I_n - I_{n-1}| > T_n  (and |I_n - I_{n-2}| > T_n with the 3-frame test)
//   foreground <=> |I_n - B_n| > T_n
//   B_{n+1} = a B_n + (1 - a) I_n,  T_{n+1} = a T_n + (1 - a) c |I_n - B_n|   where stationary
// The adaptive variants multiply T_n by the per-pixel scale of §5 (ParameterMaps).

#include <opencv2/core.hpp>

#include <vector>

#include "vigil/detect/params.hpp"

namespace vigil::detect {

struct CollinsParams {
  // Per-frame update weight. The paper gives none ("close to one"); at 1 fps 0.9 is a 10-s time
  // constant (ALGORITHMS.md A.1 [SUG]: 0.7-0.9 at ~1 fps).
  double alpha = 0.9;
  // Our choice: stationary foreground pixels (slowly growing smoke) are absorbed ~20x slower, so
  // a plume growing by less than the threshold per frame is not learnt away in seconds, while
  // lasting scene changes (a light ramp) still fade into the background.
  double alpha_foreground = 0.995;
  double c = 5.0;        // Collins' threshold factor
  double t0_grey = 6.0;  // initial threshold (Bilkent code's "sogliaEmpirica")
  double t_min_grey = 3.0, t_max_grey = 60.0;  // ALGORITHMS.md A.1 [SUG] clamp
  bool three_frame = true;                     // Collins' 3-frame moving test
  // Our choice: before the tests the background is scaled by the frame's global gain
  // mean(I) / mean(B), so an auto-exposure step or a light ramp, which changes the whole frame
  // at once, is not read as motion everywhere; smoke changes a small part and barely moves it.
  bool gain_compensation = true;
};

// Registers the background's tunable numbers (alpha, c, t0, t_min) under those names.
void add_parameters(ParamTable& table, CollinsParams& params);

class CollinsBackground {
 public:
  explicit CollinsBackground(CollinsParams params) : params_(params) {}
  // Classifies the frame against the current background (foreground 255/0, same size), then
  // updates the background and threshold. threshold_scale: per-pixel factor on T (empty = one, for
  // the standard variants).
  void apply(const cv::Mat1b& luma, const cv::Mat1f& threshold_scale, cv::Mat1b& foreground);
  const cv::Mat1f& background() const { return background_; }
  bool initialised() const { return !background_.empty(); }
  // The frame before the last one applied (I_n-1 after apply(I_n)).
  const cv::Mat1b& before_previous() const { return before_previous_; }

 private:
  CollinsParams params_;
  cv::Mat1f background_, threshold_;
  cv::Mat1b previous_, before_previous_;
  std::vector<float> ones_;
};

}  // namespace vigil::detect
