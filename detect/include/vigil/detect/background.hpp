#pragma once
// The hybrid background of Collins et al. (VSAM, CMU-RI-TR-00-12) with its adaptive per-pixel
// threshold, as Method 1 (Töreyin 2005, step 1) and Method 3 (slow motion) use it.
// ALGORITHMS.md A.1:
//   moving     <=> |I_n - I_{n-1}| > T_n  (and |I_n - I_{n-2}| > T_n with the 3-frame test)
//   foreground <=> |I_n - B_n| > T_n
//   B_{n+1} = a B_n + (1 - a) I_n,  T_{n+1} = a T_n + (1 - a) c |I_n - B_n|   where stationary
// The adaptive variants multiply T_n by the per-pixel scale of §5 (ParameterMaps).
// Optionally (Method 3, our choice) a second test on the same background finds thin changes
// that brighten too slowly for T_n: see CollinsParams::thin_width_px.

#include <opencv2/core.hpp>

#include <vector>

#include "vigil/detect/image_ops.hpp"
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
  // Our choice, 0 = Collins' form: c |I_n - B_n| enters T's update at most rise_max T_n, so that
  // T rises by at most (1 - a)(rise_max - 1) of itself per frame. In Collins' form T follows 5x
  // the lag of the background behind a slow brightening and so stays above that lag for good:
  // on seed 3's smoke14 (a 2-px column at 9.8 km coming up by ~1.5 grey a frame) T went from
  // 3.4 to 30 grey while |I - B| reached 10 (docs/EVALUATION.md, fifteenth pass).
  double rise_max = 0.0;
  // The thin-change test (our choice; 0 = off): besides |I_n - B_n| > T_n, a pixel is foreground
  // when its change stands out from its row's neighbours, |h_n| > H_n, with h_n = (I_n - B_n)
  // minus its mean over a box this wide centred on it (of the box's pixels that are background
  // to the first test), and H_n its own threshold, updated as T_n is where stationary from |h_n|
  // with its rise limited to thin_rise_max. Its foreground is learnt slowly (alpha_foreground)
  // as the first test's is. A slow change over a wide area (a cloud shadow leaving the land,
  // haze thinning) cancels in h; a distant plume's column, a few pixels wide, does not, and the
  // rise limit keeps H from outrunning it.
  double thin_width_px = 0.0;
  double thin_rise_max = 2.0;
};

// Registers the background's tunable numbers (alpha, c, t0, t_min, rise_max, thin_width_px,
// thin_rise_max) under those names.
void add_parameters(ParamTable& table, CollinsParams& params);

class CollinsBackground {
 public:
  explicit CollinsBackground(CollinsParams params) : params_(params) {}
  // Classifies the frame against the current background (foreground 255/0, same size), then
  // updates the background and threshold. threshold_scale: per-pixel factor on T (empty = one, for
  // the standard variants).
  void apply(const cv::Mat1b& luma, const cv::Mat1f& threshold_scale, cv::Mat1b& foreground);
  // Where `wide` runs, the thin-change test's box is wide_px wide instead of thin_width_px (the
  // adaptive variants: ParameterMaps::far_ground). Empty: thin_width_px everywhere.
  void set_wide_box(ColumnRuns wide, double wide_px);
  // The background's time constant per pixel in multiples of alpha's, where it is not one
  // (ParameterMaps::background_time_scale): there its update rate where stationary and
  // background is (1 - alpha) / scale. Empty: alpha everywhere.
  void set_time_scale(ValueRuns scale);
  const cv::Mat1f& background() const { return background_; }
  bool initialised() const { return !background_.empty(); }
  // The frame before the last one applied (I_n-1 after apply(I_n)).
  const cv::Mat1b& before_previous() const { return before_previous_; }

 private:
  CollinsParams params_;
  cv::Mat1f background_, threshold_;
  ValueRuns time_scale_;
  std::vector<float> background_rate_;  // a row's 1 - update weight, where time_scale_ has runs
  cv::Mat1b previous_, before_previous_;
  cv::Mat1w thin_threshold_;  // H_n in 1/256 grey, only with the thin-change test
  std::vector<float> ones_;   // the scale of a row when none is given
  // Per row, with the thin-change test: h_n; I_n - B_n where background, 0 where not; 1 where
  // background, 0 where not; the box's sums of the two.
  std::vector<float> thin_row_, masked_, background_flag_, box_sum_, box_count_;
  // The wide box: where it applies, its radius.
  ColumnRuns wide_;
  int wide_radius_ = 0;

  template <bool kThin>
  void apply_rows(const cv::Mat1b& luma, const cv::Mat1f& threshold_scale, float gain,
                  cv::Mat1b& foreground);
  // Row v's background update rates where the time scale has runs there; nullptr where not.
  const float* background_rate_row(int v, int cols);
  void thin_change_row(const std::uint8_t* in, const float* bg, const float* th, const float* scale,
                       float gain, int v, int cols);
};

}  // namespace vigil::detect
