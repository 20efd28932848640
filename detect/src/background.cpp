#include "vigil/detect/background.hpp"

#include <algorithm>
#include <cmath>

namespace vigil::detect {

void CollinsBackground::apply(const cv::Mat1b& luma, const cv::Mat1f& threshold_scale,
                              cv::Mat1b& foreground) {
  foreground.create(luma.size());
  if (background_.empty() || background_.size() != luma.size()) {
    luma.convertTo(background_, CV_32F);  // B_0 = I_0
    threshold_ = cv::Mat1f(luma.size(), float(params_.t0_grey));
    previous_ = luma.clone();
    before_previous_ = luma.clone();
    foreground.setTo(0);
    return;
  }
  const float a = float(params_.alpha), a_fg = float(params_.alpha_foreground);
  const float c = float(params_.c);
  const float t_min = float(params_.t_min_grey), t_max = float(params_.t_max_grey);
  const bool three = params_.three_frame;
  const double mean_bg = cv::mean(background_)[0];
  const float gain =
      params_.gain_compensation && mean_bg > 1.0 ? float(cv::mean(luma)[0] / mean_bg) : 1.0f;
  for (int v = 0; v < luma.rows; ++v) {
    const std::uint8_t* __restrict in = luma.ptr(v);
    std::uint8_t* __restrict prev = previous_.ptr(v);
    std::uint8_t* __restrict prev2 = before_previous_.ptr(v);
    const float* __restrict scale = threshold_scale.ptr<float>(v);
    float* __restrict bg = background_.ptr<float>(v);
    float* __restrict th = threshold_.ptr<float>(v);
    std::uint8_t* __restrict fg = foreground.ptr(v);
    // Branch-free so that the compiler vectorises the row.
    for (int u = 0; u < luma.cols; ++u) {
      const float i = in[u], b = gain * bg[u], thr = th[u];
      const float t = thr * scale[u];
      const bool moving =
          (std::abs(i - float(prev[u])) > t) & (!three | (std::abs(i - float(prev2[u])) > t));
      const float diff = std::abs(i - b);
      const bool is_fg = diff > t;
      fg[u] = is_fg ? 255 : 0;
      // Stationary: background follows (slowly where foreground); threshold only where
      // background. Moving: both kept.
      const float rate = moving ? 0.0f : is_fg ? 1 - a_fg : 1 - a;
      bg[u] = b + rate * (i - b);
      const float t_new = std::clamp(a * thr + (1 - a) * c * diff, t_min, t_max);
      th[u] = (moving | is_fg) ? thr : t_new;
      prev2[u] = prev[u];
      prev[u] = in[u];
    }
  }
}

}  // namespace vigil::detect
