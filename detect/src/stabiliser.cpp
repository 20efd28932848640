#include "vigil/detect/stabiliser.hpp"

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "vigil/detect/image_ops.hpp"

namespace vigil::detect {
namespace {

// Gauss-Newton steps per pyramid level, and the step below which it has converged, px.
constexpr int kIterations = 12;
constexpr double kConvergedPx = 0.005;
// The frames over which a shake is told from a drift (Stabiliser::shaking).
constexpr int kShakeFrames = 8;
// Measured frames in a row out of the agreeing group that retire a window.
constexpr int kStrikesToRetire = 3;
// The smallest mean structure of a window, grey^2 per px^2 (the smaller eigenvalue of the
// filtered gradients' second-moment matrix per pixel): below it a window holds little more than
// sensor noise (a flat view with 1.5-DN noise stays below it, tests/detect/test_stabiliser.cpp),
// and a shift measured in it would be noise.
constexpr double kMinStructure = 0.1;

// Sensor and JPEG noise smoothed away and the basin of convergence widened (Gaussian, sigma 1
// px), and shading slower than a few pixels taken out (a 15-px box mean, sigma ~4 px, at a
// third of a Gaussian's cost): cloud shadows drifting over the land and light ramps change that
// part of a view, while the terrain's fine texture, what a shake moves, is in the rest.
void filter(const cv::Mat& grey, cv::Mat& out, cv::Mat& scratch) {
  grey.convertTo(out, CV_32F);
  cv::blur(out, scratch, cv::Size(15, 15));
  cv::GaussianBlur(out, out, cv::Size(5, 5), 1.0);
  out -= scratch;
}

double smaller_eigenvalue(double xx, double xy, double yy) {
  return 0.5 * (xx + yy - std::sqrt((xx - yy) * (xx - yy) + 4 * xy * xy));
}

// The mean |fine texture| (filter()) over the sky seen from the top, grey levels, from which the
// sky holds clouds and is left out of the windows' measure (our choice: on the suite's first
// frames a clear sky reads 0.40-0.73, a sky with clouds 1.78-2.86; docs/EVALUATION.md,
// forty-second pass). A clear sky is kept: the skyline under it is a static edge, the most
// precise texture a window can hold.
constexpr double kCloudTextureGrey = 1.25;
// How far below a cloudy sky a pixel's fine texture still reads the clouds, px: the 15-px box
// mean of filter() reaches 7 px, the Gaussian and the gradients 2 more.
constexpr int kSkyReachPx = 9;

// Zero mean and unit deviation over the land pixels, so a gain or offset between frames is not
// read as a shift.
cv::Mat1f normalised(const cv::Mat1f& window, const cv::Mat1b& land) {
  cv::Scalar mean, deviation;
  cv::meanStdDev(window, mean, deviation, land);
  cv::Mat1f out;
  window.convertTo(out, CV_32F, 1.0 / std::max(deviation[0], 1e-6),
                   -mean[0] / std::max(deviation[0], 1e-6));
  return out;
}

}  // namespace

void shift_bilinear(const cv::Mat& bgr, cv::Point2d shift, cv::Mat& out) {
  CV_Assert(bgr.type() == CV_8UC3);
  out.create(bgr.size(), bgr.type());
  const int ix = int(std::floor(shift.x)), iy = int(std::floor(shift.y));
  // Weights in 1/256: per axis they sum to 256, so every product fits 16 bits.
  const auto weight = [](double fraction) { return std::uint16_t(std::lround(fraction * 256)); };
  const std::uint16_t wx1 = weight(shift.x - ix), wy1 = weight(shift.y - iy);
  const std::uint16_t wx0 = std::uint16_t(256 - wx1), wy0 = std::uint16_t(256 - wy1);
  const int w = bgr.cols, h = bgr.rows, n = 3 * w;
#if CV_SIMD128
  const cv::v_uint16x8 v_wx0 = cv::v_setall_u16(wx0), v_wx1 = cv::v_setall_u16(wx1);
  const cv::v_uint16x8 v_wy0 = cv::v_setall_u16(wy0), v_wy1 = cv::v_setall_u16(wy1);
  const cv::v_uint16x8 v_half = cv::v_setall_u16(128);
#endif
  // Columns whose two samples are both inside the frame, where no clamping is needed.
  const int first = std::clamp(-ix, 0, w), last = std::clamp(w - 2 - ix, -1, w - 1);
  std::vector<std::uint16_t> rows[2] = {std::vector<std::uint16_t>(std::size_t(n)),
                                        std::vector<std::uint16_t>(std::size_t(n))};
  // The horizontal pass of one source row, rounded back to grey levels.
  const auto horizontal = [&](int y, std::uint16_t* dst) {
    const std::uint8_t* src = bgr.ptr<std::uint8_t>(std::clamp(y, 0, h - 1));
    const auto at = [&](int x, int c) { return src[3 * std::clamp(x, 0, w - 1) + c]; };
    const auto clamped = [&](int from, int to) {  // columns whose samples need clamping
      for (int x = from; x < to; ++x)
        for (int c = 0; c < 3; ++c)
          dst[3 * x + c] =
              std::uint16_t((wx0 * at(x + ix, c) + wx1 * at(x + ix + 1, c) + 128) >> 8);
    };
    clamped(0, std::min(first, w));
    if (first <= last) {
      const std::uint8_t* __restrict a = src + 3 * (first + ix);
      std::uint16_t* __restrict d = dst + 3 * first;
      const int m = 3 * (last - first + 1);
      int k = 0;
#if CV_SIMD128
      // Sixteen values at a time in 16-bit lanes, as the scalar loop's arithmetic: every
      // product and sum fits 16 bits (the weights sum to 256), which the compiler cannot know
      // and so widens to 32.
      for (; k + 16 <= m; k += 16) {
        cv::v_uint16x8 left[2], right[2];
        cv::v_expand(cv::v_load(a + k), left[0], left[1]);
        cv::v_expand(cv::v_load(a + k + 3), right[0], right[1]);
        for (int part = 0; part < 2; ++part)
          cv::v_store(d + k + 8 * part, cv::v_shr<8>(cv::v_mul_wrap(v_wx0, left[part]) +
                                                     cv::v_mul_wrap(v_wx1, right[part]) + v_half));
      }
#endif
      for (; k < m; ++k)
        d[k] = std::uint16_t((wx0 * a[k] + wx1 * a[k + 3] + 128) >> 8);
    }
    clamped(std::max(last + 1, first), w);
  };
  horizontal(iy, rows[0].data());
  for (int y = 0; y < h; ++y) {
    const std::uint16_t* upper = rows[y % 2].data();
    std::uint16_t* lower = rows[(y + 1) % 2].data();
    horizontal(y + iy + 1, lower);  // the next output row's upper row
    std::uint8_t* __restrict d = out.ptr<std::uint8_t>(y);
    int k = 0;
#if CV_SIMD128
    for (; k + 16 <= n; k += 16) {
      cv::v_uint16x8 blended[2];
      for (int part = 0; part < 2; ++part)
        blended[part] =
            cv::v_shr<8>(cv::v_mul_wrap(v_wy0, cv::v_load(upper + k + 8 * part)) +
                         cv::v_mul_wrap(v_wy1, cv::v_load(lower + k + 8 * part)) + v_half);
      cv::v_store(d + k, cv::v_pack(blended[0], blended[1]));
    }
#endif
    for (; k < n; ++k)
      d[k] = std::uint8_t((wy0 * upper[k] + wy1 * lower[k] + 128) >> 8);
  }
}

// The shift p (px) at which the window of `source` centred at its centre + p matches the level's
// reference, from the starting guess p. source is the window with a margin on each side; window
// is scratch space. The error reference - normalised(window) is never formed: its products with
// the gradients are sums the level keeps and two dot products with the window.
std::optional<cv::Point2d> Stabiliser::align(const cv::Mat& source, const Level& level,
                                             cv::Point2d p, double max_shift_px,
                                             cv::Mat1f& window) {
  const cv::Point2d centre((source.cols - 1) / 2.0, (source.rows - 1) / 2.0);
  for (int k = 0; k < kIterations; ++k) {
    cv::getRectSubPix(source, level.grad_x.size(), cv::Point2f(centre + p), window, CV_32F);
    cv::Scalar mean, deviation;
    cv::meanStdDev(window, mean, deviation, level.land);
    const double scale = 1.0 / std::max(deviation[0], 1e-6);
    const auto b = [&](const cv::Mat1f& grad, double grad_reference, double grad_sum) {
      return grad_reference - scale * (grad.dot(window) - mean[0] * grad_sum);
    };
    const cv::Vec2d step = level.inverse_hessian *
                           cv::Vec2d(b(level.grad_x, level.grad_x_reference, level.grad_x_sum),
                                     b(level.grad_y, level.grad_y_reference, level.grad_y_sum));
    p += cv::Point2d(step[0], step[1]);
    if (!(std::abs(p.x) <= max_shift_px && std::abs(p.y) <= max_shift_px)) return std::nullopt;
    if (std::hypot(step[0], step[1]) < kConvergedPx) return p;
  }
  return std::nullopt;  // not converged: no clear single shift (a large moving object)
}

bool Stabiliser::shaking() const {
  // The spread of the frame-to-frame steps of the measured shift about their mean: a shake's
  // steps are as large as the shake (~1.2 px for +-1 px), a drift's are all alike (~0.01 px).
  if (recent_.size() < 3) return false;  // two steps
  std::vector<cv::Point2d> steps;
  cv::Point2d mean;
  for (std::size_t k = 1; k < recent_.size(); ++k) {
    steps.push_back(recent_[k] - recent_[k - 1]);
    mean += steps.back() / double(recent_.size() - 1);
  }
  double sum_squares = 0;
  for (const cv::Point2d& step : steps)
    sum_squares += (step - mean).dot(step - mean);
  return std::sqrt(sum_squares / double(steps.size())) >= params_.shake_min_px;
}

void Stabiliser::set_reference(Window& window, const cv::Mat1f& luma, const cv::Mat1b& land) {
  cv::Mat1f half;
  cv::pyrDown(luma, half);
  // A half-resolution pixel reads the full-resolution ones within 2 px (pyrDown's 5 x 5 kernel).
  cv::Mat1b eroded, half_land;
  cv::erode(land, eroded, cv::Mat(), cv::Point(-1, -1), 2);
  cv::resize(eroded, half_land, half.size(), 0, 0, cv::INTER_NEAREST);
  const cv::Mat1f* sources[2] = {&luma, &half};
  const cv::Mat1b* lands[2] = {&land, &half_land};
  for (int l = 0; l < 2; ++l) {
    Level& level = window.levels[l];
    // A window that holds no sky left out keeps no mask: its measure reads every pixel, at no
    // cost in the per-frame steps (cv::meanStdDev without a mask).
    const bool all_land = cv::countNonZero(*lands[l]) == int(lands[l]->total());
    level.land = all_land ? cv::Mat1b() : lands[l]->clone();
    const cv::Mat1f reference = normalised(*sources[l], level.land);
    cv::Sobel(reference, level.grad_x, CV_32F, 1, 0, 3, 1.0 / 8);
    cv::Sobel(reference, level.grad_y, CV_32F, 0, 1, 3, 1.0 / 8);
    if (!all_land) {
      // The sky's pixels take no part: their gradients are zero.
      level.grad_x.setTo(0, level.land == 0);
      level.grad_y.setTo(0, level.land == 0);
    }
    const double xx = level.grad_x.dot(level.grad_x), yy = level.grad_y.dot(level.grad_y);
    const double xy = level.grad_x.dot(level.grad_y);
    level.inverse_hessian = cv::Matx22d(xx, xy, xy, yy).inv();
    level.grad_x_reference = level.grad_x.dot(reference);
    level.grad_y_reference = level.grad_y.dot(reference);
    level.grad_x_sum = cv::sum(level.grad_x)[0];
    level.grad_y_sum = cv::sum(level.grad_y)[0];
  }
}

std::optional<cv::Point2d> Stabiliser::measure(const cv::Mat& bgr, Window& window) {
  const cv::Rect crop = grown_by(window.rect, window_margin_px());
  cv::cvtColor(bgr(crop), grey_, cv::COLOR_BGR2GRAY);
  filter(grey_, smooth_, scratch_);
  cv::pyrDown(smooth_, half_);
  const Level &fine = window.levels[0], &coarse = window.levels[1];
  const auto coarse_shift = align(half_, coarse, {}, params_.max_shift_px / 2, sampled_);
  if (!coarse_shift) return std::nullopt;
  return align(smooth_, fine, 2.0 * *coarse_shift, params_.max_shift_px, sampled_);
}

int Stabiliser::window_margin_px() const {
  // Even, so that the half-resolution level's window starts on a whole pixel.
  return 2 * int(std::ceil((params_.max_shift_px + 2) / 2));
}

bool Stabiliser::choose_windows(const cv::Mat& bgr) {
  windows_.clear();
  const int margin = window_margin_px();
  // Small enough that 3 x 2 windows fit side by side; even, for the half-resolution level.
  const int side =
      std::min({params_.window_px, (bgr.cols - 2 * margin) / 3, (bgr.rows * 2 / 3 - margin) / 2}) &
      ~1;
  if (side < 32) return false;
  cv::Mat grey, luma, scratch;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  filter(grey, luma, scratch);
  // The pixels measured: all but a sky that holds clouds (kCloudTextureGrey).
  cv::Mat1b sky(bgr.size(), std::uint8_t(0)), land(bgr.size(), std::uint8_t(255));
  mark_sky_from_top(bgr, params_.sky, sky, 255);
  if (cv::countNonZero(sky) > 0 && cv::mean(cv::abs(luma), sky)[0] >= kCloudTextureGrey) {
    // With the rows below it whose fine texture the clouds' change reaches (kSkyReachPx).
    cv::dilate(sky, sky, cv::getStructuringElement(cv::MORPH_RECT, {1, 2 * kSkyReachPx + 1}));
    land.setTo(0, sky);
  }
  cv::Mat1f gx, gy;
  cv::Sobel(luma, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(luma, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  gx.setTo(0, land == 0);
  gy.setTo(0, land == 0);
  cv::Mat sums[3];
  cv::integral(gx.mul(gx), sums[0], CV_64F);
  cv::integral(gx.mul(gy), sums[1], CV_64F);
  cv::integral(gy.mul(gy), sums[2], CV_64F);
  const auto sum = [&](int k, const cv::Rect& r) {
    const cv::Mat1d& s = sums[k];
    return s(r.y + r.height, r.x + r.width) - s(r.y, r.x + r.width) - s(r.y + r.height, r.x) +
           s(r.y, r.x);
  };
  // Windows ranked by the strength of their weaker direction of texture (Shi and Tomasi's
  // criterion for a trackable feature, on the whole window), on a grid of half-window steps;
  // the best ones that do not overlap are kept.
  std::vector<std::pair<double, cv::Rect>> ranked;
  const int step = std::max(side / 2, 1);
  // Only below the top third of the view: a mast camera sees land there, while above the
  // horizon clouds drift through a window and carry its measure with them.
  for (int y = std::max(margin, bgr.rows / 3); y + side + margin <= bgr.rows; y += step)
    for (int x = margin; x + side + margin <= bgr.cols; x += step) {
      const cv::Rect r(x, y, side, side);
      const double structure = smaller_eigenvalue(sum(0, r), sum(1, r), sum(2, r)) / r.area();
      if (structure >= kMinStructure) ranked.emplace_back(structure, r);
    }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [structure, rect] : ranked) {
    if (int(windows_.size()) >= params_.windows) break;
    if (std::any_of(windows_.begin(), windows_.end(),
                    [&](const Window& w) { return (w.rect & rect).area() > 0; }))
      continue;
    Window w;
    w.rect = rect;
    // Filtered as measure() filters: from the window and its margin alone.
    cv::cvtColor(bgr(grown_by(rect, margin)), grey_, cv::COLOR_BGR2GRAY);
    filter(grey_, smooth_, scratch_);
    set_reference(w, smooth_(cv::Rect(margin, margin, side, side)), land(rect));
    windows_.push_back(std::move(w));
  }
  return !windows_.empty();
}

void Stabiliser::start_reference(const cv::Mat& bgr, double t_s) {
  choose_windows(bgr);
  reference_t_s_ = t_s;
}

std::optional<cv::Point2d> Stabiliser::measure_shift(const cv::Mat& bgr) {
  std::vector<std::pair<Window*, cv::Point2d>> measured;
  for (Window& w : windows_)
    if (w.strikes < kStrikesToRetire)
      if (const auto s = measure(bgr, w)) measured.emplace_back(&w, *s);
  // A shake moves every window alike; clouds or shadows drifting through a window move its
  // content alone, and a window whose texture runs one way (a ridge line) leaves the other axis
  // loose. The shift is the mean of the largest group of windows that agree with one of them
  // within agreement_px, when it holds windows_agreeing of them.
  std::vector<std::size_t> best;
  for (const auto& [anchor_window, anchor] : measured) {
    std::vector<std::size_t> group;
    for (std::size_t k = 0; k < measured.size(); ++k)
      if (cv::norm(measured[k].second - anchor) <= params_.agreement_px) group.push_back(k);
    if (group.size() > best.size()) best = std::move(group);
  }
  if (int(best.size()) < std::min(params_.windows_agreeing, int(windows_.size())))
    return std::nullopt;
  // A window out of the group kStrikesToRetire measured frames in a row follows content of its
  // own and is no longer asked (until the windows are chosen anew with the next reference).
  for (std::size_t k = 0; k < measured.size(); ++k) {
    Window& w = *measured[k].first;
    w.strikes = std::find(best.begin(), best.end(), k) != best.end() ? 0 : w.strikes + 1;
  }
  cv::Point2d shift;
  for (std::size_t k : best)
    shift += measured[k].second / double(best.size());
  return shift;
}

std::optional<cv::Point2d> Stabiliser::apply(const cv::Mat& bgr, double t_s, cv::Mat& out) {
  if (!params_.enabled) return std::nullopt;
  last_shift_px_ = {};
  if (bgr.size() != frame_size_) {
    frame_size_ = bgr.size();
    recent_.assign(1, cv::Point2d());  // the reference frame itself
    start_reference(bgr, t_s);
    return std::nullopt;
  }
  const std::optional<cv::Point2d> shift = measure_shift(bgr);
  if (!shift) return std::nullopt;
  last_shift_px_ = *shift;
  recent_.push_back(*shift);
  if (int(recent_.size()) > kShakeFrames) recent_.pop_front();
  const bool still = cv::norm(*shift) < params_.min_shift_px;
  const bool compensate = !still && shaking();
  if (compensate) {
    // out(x) = bgr(x + shift): the content moved by shift is moved back.
    shift_bilinear(bgr, *shift, out);
  }
  // Renewed from a frame aligned with the reference, so it keeps the first frame's alignment.
  if ((still || compensate) && t_s - reference_t_s_ >= params_.reference_period_s)
    start_reference(compensate ? out : bgr, t_s);
  return compensate ? shift : std::nullopt;
}

}  // namespace vigil::detect
