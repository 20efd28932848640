#include "vigil/detect/stabiliser.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "vigil/detect/image_ops.hpp"

namespace vigil::detect {
namespace {

// Gauss-Newton steps per pyramid level, and the step below which it has converged, px.
constexpr int kIterations = 12;
constexpr double kConvergedPx = 0.005;
// The smallest mean structure of the window, grey^2 per px^2 (the smaller eigenvalue of the
// gradients' second-moment matrix per pixel): below it the window is sensor noise (~0.1 after
// the pre-smoothing at sigma 1.5 DN) or a flat sky, and a shift measured on it would be noise.
constexpr double kMinStructure = 0.25;

// Sensor and JPEG noise smoothed away, and the basin of convergence widened: sigma 1 px.
void smooth(const cv::Mat& grey, cv::Mat& out) {
  grey.convertTo(out, CV_32F);
  cv::GaussianBlur(out, out, cv::Size(5, 5), 1.0);
}

double smaller_eigenvalue(double xx, double xy, double yy) {
  return 0.5 * (xx + yy - std::sqrt((xx - yy) * (xx - yy) + 4 * xy * xy));
}

// Zero mean and unit deviation, so a gain or offset between frames is not read as a shift.
cv::Mat1f normalised(const cv::Mat1f& window) {
  cv::Scalar mean, deviation;
  cv::meanStdDev(window, mean, deviation);
  cv::Mat1f out;
  window.convertTo(out, CV_32F, 1.0 / std::max(deviation[0], 1e-6),
                   -mean[0] / std::max(deviation[0], 1e-6));
  return out;
}

// The shift p (px) at which the window of `source` centred at its centre + p matches the level's
// reference, from the starting guess p. source is the window with a margin on each side.
std::optional<cv::Point2d> align(const cv::Mat& source, const cv::Mat1f& reference,
                                 const cv::Mat1f& grad_x, const cv::Mat1f& grad_y,
                                 const cv::Matx22d& inverse_hessian, cv::Point2d p,
                                 double max_shift_px, cv::Mat1f& window) {
  const cv::Point2d centre((source.cols - 1) / 2.0, (source.rows - 1) / 2.0);
  for (int k = 0; k < kIterations; ++k) {
    cv::getRectSubPix(source, reference.size(), cv::Point2f(centre + p), window, CV_32F);
    const cv::Mat1f error = reference - normalised(window);
    const cv::Vec2d b(grad_x.dot(error), grad_y.dot(error));
    const cv::Vec2d step = inverse_hessian * b;
    p += cv::Point2d(step[0], step[1]);
    if (!(std::abs(p.x) <= max_shift_px && std::abs(p.y) <= max_shift_px)) return std::nullopt;
    if (std::hypot(step[0], step[1]) < kConvergedPx) {
      cv::getRectSubPix(source, reference.size(), cv::Point2f(centre + p), window, CV_32F);
      return p;
    }
  }
  return std::nullopt;  // not converged: no clear single shift (a large moving object)
}

}  // namespace

void Stabiliser::set_reference(const cv::Mat1f& window_luma, double t_s) {
  cv::Mat1f half;
  cv::pyrDown(window_luma, half);
  const cv::Mat1f* sources[2] = {&window_luma, &half};
  for (int l = 0; l < 2; ++l) {
    Level& level = levels_[l];
    level.reference = normalised(*sources[l]);
    cv::Sobel(level.reference, level.grad_x, CV_32F, 1, 0, 3, 1.0 / 8);
    cv::Sobel(level.reference, level.grad_y, CV_32F, 0, 1, 3, 1.0 / 8);
    const double xx = level.grad_x.dot(level.grad_x), yy = level.grad_y.dot(level.grad_y);
    const double xy = level.grad_x.dot(level.grad_y);
    level.inverse_hessian = cv::Matx22d(xx, xy, xy, yy).inv();
  }
  reference_t_s_ = t_s;
}

std::optional<cv::Point2d> Stabiliser::measure(const cv::Mat& bgr) {
  const int margin = window_margin_px();
  const cv::Rect crop = grown_by(window_, margin);
  cv::cvtColor(bgr(crop), grey_, cv::COLOR_BGR2GRAY);
  smooth(grey_, smooth_);
  cv::Mat half;
  cv::pyrDown(smooth_, half);
  const Level &fine = levels_[0], &coarse = levels_[1];
  const auto coarse_shift =
      align(half, coarse.reference, coarse.grad_x, coarse.grad_y, coarse.inverse_hessian, {},
            params_.max_shift_px / 2, window_luma_);
  if (!coarse_shift) return std::nullopt;
  return align(smooth_, fine.reference, fine.grad_x, fine.grad_y, fine.inverse_hessian,
               2.0 * *coarse_shift, params_.max_shift_px, window_luma_);
}

int Stabiliser::window_margin_px() const {
  // Even, so that the half-resolution level's window starts on a whole pixel.
  return 2 * int(std::ceil((params_.max_shift_px + 2) / 2));
}

bool Stabiliser::choose_window(const cv::Mat& bgr) {
  const int margin = window_margin_px();
  const int side = std::min({params_.window_px, bgr.cols - 2 * margin, bgr.rows - 2 * margin}) &
                   ~1;  // even, for the half-resolution level
  if (side < 32) return false;
  cv::Mat grey, luma;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  smooth(grey, luma);
  cv::Mat1f gx, gy;
  cv::Sobel(luma, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(luma, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  cv::Mat sums[3];
  cv::integral(gx.mul(gx), sums[0], CV_64F);
  cv::integral(gx.mul(gy), sums[1], CV_64F);
  cv::integral(gy.mul(gy), sums[2], CV_64F);
  const auto sum = [&](int k, const cv::Rect& r) {
    const cv::Mat1d& s = sums[k];
    return s(r.y + r.height, r.x + r.width) - s(r.y, r.x + r.width) - s(r.y + r.height, r.x) +
           s(r.y, r.x);
  };
  // The window whose weaker direction of texture is strongest (Shi and Tomasi's criterion for a
  // trackable feature, on the whole window), on a grid of quarter-window steps.
  double best = -1;
  const int step = std::max(side / 4, 1);
  for (int y = margin; y + side + margin <= bgr.rows; y += step)
    for (int x = margin; x + side + margin <= bgr.cols; x += step) {
      const cv::Rect r(x, y, side, side);
      const double structure = smaller_eigenvalue(sum(0, r), sum(1, r), sum(2, r));
      if (structure > best) {
        best = structure;
        window_ = r;
      }
    }
  if (!(best / (double(side) * side) >= kMinStructure)) return false;
  window_luma_ = luma(window_).clone();
  return true;
}

std::optional<cv::Point2d> Stabiliser::apply(const cv::Mat& bgr, double t_s, cv::Mat& out) {
  if (!params_.enabled) return std::nullopt;
  if (bgr.size() != frame_size_) {
    frame_size_ = bgr.size();
    last_shift_px_ = {};
    usable_ = choose_window(bgr);
    if (usable_) set_reference(window_luma_, t_s);
    return std::nullopt;
  }
  if (!usable_) return std::nullopt;
  const std::optional<cv::Point2d> shift = measure(bgr);
  last_shift_px_ = shift.value_or(cv::Point2d());
  if (!shift) return std::nullopt;
  // Renewed from the stabilised window, so the reference keeps the first frame's alignment.
  if (t_s - reference_t_s_ >= params_.reference_period_s) set_reference(window_luma_, t_s);
  if (std::hypot(shift->x, shift->y) < params_.min_shift_px) return std::nullopt;
  // out(x) = bgr(x + shift): the content moved by shift is moved back.
  const cv::Matx23d back(1, 0, shift->x, 0, 1, shift->y);
  cv::warpAffine(bgr, out, back, bgr.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  return shift;
}

}  // namespace vigil::detect
