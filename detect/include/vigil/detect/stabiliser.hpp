#pragma once
// Mast-shake compensation: each frame is shifted back onto a reference view of the preset before
// any method sees it, so that per-pixel background models (and the per-pixel maps) stay aligned
// when wind or a PTZ head's settling moves the image by a pixel or two (ALGORITHMS.md E.2: "0-1 px
// jitter from mast vibration"). Our choice, in both variants alike: it is not one of the paper's
// adaptations but what any background-subtraction detector on a mast needs; without it, each
// high-contrast edge becomes foreground as it moves across its pixel, frame after frame.
//
// The shift is a translation, measured with sub-pixel accuracy by Lucas-Kanade (Gauss-Newton on
// the reference's gradients, two pyramid levels) on the most textured window of the reference,
// with brightness normalised so that exposure steps and light ramps do not bias it.

#include <opencv2/core.hpp>

#include <optional>

namespace vigil::detect {

struct StabiliserParams {
  bool enabled = true;
  // Side of the square window the shift is measured on, px: ~100 000 pixels, enough texture on
  // any terrain, ~1 ms per frame (our choice).
  int window_px = 320;
  // Largest shift measured, px; a larger one (a preset change, a knock) is not compensated.
  double max_shift_px = 4.0;
  // Shifts below this are not compensated, px: a still mast's frames are handed on untouched,
  // and the warp's interpolation does not blur them (our choice; the estimate's noise on still
  // frames of the suite is ~0.01 px).
  double min_shift_px = 0.05;
  // The reference is renewed from the stabilised frame this often, s, so that it follows the
  // sun's slow change of shading (our choice).
  double reference_period_s = 600.0;
};

class Stabiliser {
 public:
  explicit Stabiliser(StabiliserParams params = {}) : params_(params) {}

  // Shifts bgr (8-bit, 3 channels) back onto the reference into out and returns the shift it
  // compensated, px (content of this frame at x was at x - shift in the reference); returns
  // nullopt and copies nothing when the shift is too small, not measurable or too large, in which
  // case the caller uses bgr as it is. The first frame (or one after a size change) becomes the
  // reference.
  std::optional<cv::Point2d> apply(const cv::Mat& bgr, double t_s, cv::Mat& out);

  // The last frame's measured shift, px (zero before a reference exists or when unmeasurable).
  cv::Point2d last_shift_px() const { return last_shift_px_; }

 private:
  struct Level {
    cv::Mat1f reference, grad_x, grad_y;  // normalised to zero mean and unit deviation
    cv::Matx22d inverse_hessian;
  };
  // Picks the most textured window of the first frame; false when none has texture enough.
  bool choose_window(const cv::Mat& bgr);
  void set_reference(const cv::Mat1f& window_luma, double t_s);
  std::optional<cv::Point2d> measure(const cv::Mat& bgr);
  int window_margin_px() const;

  StabiliserParams params_;
  cv::Size frame_size_;
  bool usable_ = false;  // a window with texture enough was found
  cv::Rect window_;      // in frame coordinates
  Level levels_[2];      // full resolution, half resolution
  double reference_t_s_ = 0;
  cv::Point2d last_shift_px_;
  cv::Mat crop_, grey_, smooth_;
  cv::Mat1f window_luma_;
};

}  // namespace vigil::detect
