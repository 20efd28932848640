#pragma once
// Mast-shake compensation: each frame is shifted back onto a reference view of the preset before
// any method sees it, so that per-pixel background models (and the per-pixel maps) stay aligned
// when wind or a PTZ head's settling moves the image by a pixel or two (ALGORITHMS.md E.2: "0-1 px
// jitter from mast vibration"). Our choice, in both variants alike: it is not one of the paper's
// adaptations but what any background-subtraction detector on a mast needs; without it, each
// high-contrast edge becomes foreground as it moves across its pixel, frame after frame.
//
// The shift is a translation, measured with sub-pixel accuracy by Lucas-Kanade (Gauss-Newton on
// the reference's gradients, two pyramid levels) in several textured windows of the land, with
// slow shading filtered out and brightness normalised so that cloud shadows, exposure steps and
// light ramps do not bias it. It is compensated only when windows agree on it and when it jumps
// from frame to frame as a shake does: what else moves a window's content (clouds, shadows,
// smoke) moves it alone, or steadily.
//
// Measured against the simulator's true shake (docs/EVALUATION.md, forty-second pass): the most
// textured windows are often those that hold the skyline, and clouds drifting above it biased all
// of them alike, so that they agreed, outvoted the land's windows and carried errors of up to
// 0.9 px. A sky that holds clouds is therefore left out of every window (StabiliserParams::sky).

#include <opencv2/core.hpp>

#include "vigil/detect/image_ops.hpp"

#include <deque>
#include <optional>
#include <vector>

namespace vigil::detect {

struct StabiliserParams {
  bool enabled = true;
  // Side of the square windows the shift is measured in, px (smaller when 3 x 2 of them do not
  // fit in the frame below its top third), and how many: the most textured that do not overlap,
  // ranked by the weaker direction of their texture (our choice).
  int window_px = 192;
  int windows = 6;
  // A shift is the mean of the largest group of windows that measure it within agreement_px of
  // one of them, and is compensated only when the group holds windows_agreeing windows, or every
  // window chosen where fewer were; a window out of the group 3 measured frames in a row is no
  // longer asked (our choice). A view with one textured window is measured by it alone (the
  // real tile's, where it is within 0.05 px of the true shake), and its shift still has to jump
  // as a shake does; until the forty-second pass such a view was never compensated. Two windows
  // on the faint texture of far land measure one shake up to ~0.15 px apart: within 0.1 px
  // (until the forty-fourth pass) they did not agree, and such a view went uncompensated
  // (docs/EVALUATION.md, forty-fourth pass).
  int windows_agreeing = 2;
  double agreement_px = 0.2;
  // Only a shaking mast is compensated: the measured shift must jump from frame to frame by
  // this much, px RMS about its mean step, over the last 8 frames. A view whose measured shift
  // creeps steadily is one whose windows hold drifting clouds or shadows (a mast does not creep
  // by tenths of a pixel per second), and warping it would move the still land (our choice).
  double shake_min_px = 0.2;
  // The sky seen from the top of the reference frame, told by its colours (mark_sky_from_top; no
  // maps, so both variants alike): where its fine texture shows clouds, it and the rows below it
  // that the windows' filter reads are left out of every window's measure; a clear sky is kept,
  // and the skyline under it is a static edge. Blue above red by 25 and clouds from 215 grey
  // (Method 3's segmentation asks 8 and 170), so that less of the hazy land under the skyline,
  // whose texture the windows need, is taken for sky; and the sky ends at 8 rows that are
  // neither (Method 3: 3), so that it reaches past the mixtures of cloud and sky that are
  // neither (our choice, docs/EVALUATION.md, forty-second pass).
  SkyLikeParams sky{25, 215, 30, 8};
  // Largest shift measured, px; a larger one (a preset change, a knock) is not compensated.
  double max_shift_px = 4.0;
  // Shifts below this are not compensated, px: a still mast's frames are handed on untouched,
  // and the warp's interpolation does not blur them (our choice; the estimate's noise on still
  // frames of the suite is ~0.01 px).
  double min_shift_px = 0.05;
  // The reference (and its windows) is renewed from a frame aligned with it this often, s, so
  // that it follows the sun's slow change of shading (our choice).
  double reference_period_s = 600.0;
};

// out(x) = bgr(x + shift), bilinear, edges replicated, to within 1.5 grey levels (weights in
// 1/256, rounded after each of its two 2-tap passes in 16 bits): cv::warpAffine's translation
// at a third of its cost (and finer: warpAffine rounds the fraction to 1/32 px).
void shift_bilinear(const cv::Mat& bgr, cv::Point2d shift, cv::Mat& out);

class Stabiliser {
 public:
  explicit Stabiliser(StabiliserParams params = {}) : params_(params) {}

  // Shifts bgr (8-bit, 3 channels) back onto the reference into out and returns the shift it
  // compensated, px (content of this frame at x was at x - shift in the reference); returns
  // nullopt and writes nothing when the shift is too small, not measurable, too large or not a
  // shake, in which case the caller uses bgr as it is. The first frame (or one after a size
  // change) becomes the reference.
  std::optional<cv::Point2d> apply(const cv::Mat& bgr, double t_s, cv::Mat& out);

  // The last frame's measured shift, px (zero before a reference exists or when unmeasurable).
  cv::Point2d last_shift_px() const { return last_shift_px_; }

 private:
  // One pyramid level of a window's reference.
  struct Level {
    cv::Mat1f grad_x, grad_y;  // of the reference normalised to zero mean and unit deviation
    cv::Matx22d inverse_hessian;
    // Sums over the window: gradient x reference, and the gradient itself.
    double grad_x_reference = 0, grad_y_reference = 0, grad_x_sum = 0, grad_y_sum = 0;
    // The pixels measured (255): all but a cloudy sky's and the rows it reaches; empty = all.
    cv::Mat1b land;
  };
  struct Window {
    cv::Rect rect;    // in frame coordinates
    Level levels[2];  // full resolution, half resolution
    int strikes = 0;  // measured frames in a row out of the agreeing group
  };
  // Picks the most textured windows of the frame and sets their references; false when none
  // has texture enough.
  bool choose_windows(const cv::Mat& bgr);
  void start_reference(const cv::Mat& bgr, double t_s);
  // luma filtered, land = the window's pixels that are measured (255)
  void set_reference(Window& window, const cv::Mat1f& luma, const cv::Mat1b& land);
  std::optional<cv::Point2d> measure(const cv::Mat& bgr, Window& window);
  std::optional<cv::Point2d> measure_shift(const cv::Mat& bgr);
  static std::optional<cv::Point2d> align(const cv::Mat& source, const Level& level, cv::Point2d p,
                                          double max_shift_px, cv::Mat1f& window);
  int window_margin_px() const;
  bool shaking() const;

  StabiliserParams params_;
  cv::Size frame_size_;
  std::vector<Window> windows_;
  double reference_t_s_ = 0;
  cv::Point2d last_shift_px_;
  std::deque<cv::Point2d> recent_;  // the last frames' measured shifts
  cv::Mat grey_, smooth_, half_, scratch_;
  cv::Mat1f sampled_;
};

}  // namespace vigil::detect
