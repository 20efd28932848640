#include "vigil/detect/background.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>

namespace vigil::detect {

void add_parameters(ParamTable& table, CollinsParams& params) {
  table.add("alpha", &params.alpha);
  table.add("c", &params.c);
  table.add("t0", &params.t0_grey);
  table.add("t_min", &params.t_min_grey);
}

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
  if (!threshold_scale.empty()) CV_Assert(threshold_scale.size() == luma.size());
  ones_.resize(std::size_t(luma.cols), 1.0f);  // the scale of every row when none is given
  for (int v = 0; v < luma.rows; ++v) {
    const std::uint8_t* __restrict in = luma.ptr(v);
    std::uint8_t* __restrict prev = previous_.ptr(v);
    std::uint8_t* __restrict prev2 = before_previous_.ptr(v);
    const float* __restrict scale =
        threshold_scale.empty() ? ones_.data() : threshold_scale.ptr<float>(v);
    float* __restrict bg = background_.ptr<float>(v);
    float* __restrict th = threshold_.ptr<float>(v);
    std::uint8_t* __restrict fg = foreground.ptr(v);
    int u = 0;
#if CV_SIMD128
    // Sixteen pixels at a time with OpenCV's universal intrinsics (SSE2 here, NEON on the mast):
    // the same arithmetic as the scalar tail below.
    const cv::v_float32x4 v_gain = cv::v_setall_f32(gain), v_a = cv::v_setall_f32(a);
    const cv::v_float32x4 v_c = cv::v_setall_f32((1 - a) * c);
    const cv::v_float32x4 v_rate_bg = cv::v_setall_f32(1 - a),
                          v_rate_fg = cv::v_setall_f32(1 - a_fg);
    const cv::v_float32x4 v_zero = cv::v_setzero_f32();
    const cv::v_float32x4 v_min = cv::v_setall_f32(t_min), v_max = cv::v_setall_f32(t_max);
    const cv::v_float32x4 v_two_frame = three ? v_zero : (v_zero == v_zero);  // all ones
    // 16 bytes per load (unaligned loads are defined; OpenCV's 4-byte v_load_expand_q reads
    // through a misaligned int pointer, which UBSan rightly flags), widened to 4 x 4 floats.
    const auto widen = [](const std::uint8_t* p, cv::v_float32x4 out[4]) {
      cv::v_uint16x8 lo, hi;
      cv::v_expand(cv::v_load(p), lo, hi);
      cv::v_uint32x4 q[4];
      cv::v_expand(lo, q[0], q[1]);
      cv::v_expand(hi, q[2], q[3]);
      for (int k = 0; k < 4; ++k)
        out[k] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q[k]));
    };
    for (; u + 16 <= luma.cols; u += 16) {
      cv::v_float32x4 i4[4], p1_4[4], p2_4[4];
      widen(in + u, i4);
      widen(prev + u, p1_4);
      widen(prev2 + u, p2_4);
      for (int k = 0; k < 4; ++k) {
        const int x = u + 4 * k;
        const cv::v_float32x4 i = i4[k], p1 = p1_4[k], p2 = p2_4[k];
        const cv::v_float32x4 b = cv::v_load(bg + x) * v_gain, thr = cv::v_load(th + x);
        const cv::v_float32x4 t = thr * cv::v_load(scale + x);
        const cv::v_float32x4 moving =
            (cv::v_absdiff(i, p1) > t) & ((cv::v_absdiff(i, p2) > t) | v_two_frame);
        const cv::v_float32x4 diff = cv::v_absdiff(i, b);
        const cv::v_float32x4 is_fg = diff > t;
        const cv::v_float32x4 rate =
            cv::v_select(moving, v_zero, cv::v_select(is_fg, v_rate_fg, v_rate_bg));
        cv::v_store(bg + x, cv::v_muladd(rate, i - b, b));
        const cv::v_float32x4 t_new = cv::v_min(cv::v_max(v_a * thr + v_c * diff, v_min), v_max);
        cv::v_store(th + x, cv::v_select(moving | is_fg, thr, t_new));
        const int bits = cv::v_signmask(is_fg);
        for (int j = 0; j < 4; ++j)
          fg[x + j] = (bits >> j) & 1 ? 255 : 0;
      }
    }
#endif
    for (; u < luma.cols; ++u) {
      const float i = in[u], p1 = prev[u], p2 = prev2[u];
      const float b = gain * bg[u], thr = th[u];
      const float t = thr * scale[u];
      const bool moving = (std::abs(i - p1) > t) && (!three || std::abs(i - p2) > t);
      const float diff = std::abs(i - b);
      const bool is_fg = diff > t;
      fg[u] = is_fg ? 255 : 0;
      // Stationary: background follows (slowly where foreground); threshold only where
      // background. Moving: both kept.
      const float rate = moving ? 0.0f : (is_fg ? 1 - a_fg : 1 - a);
      bg[u] = b + rate * (i - b);
      th[u] = (moving || is_fg) ? thr : std::clamp(a * thr + (1 - a) * c * diff, t_min, t_max);
    }
    std::copy(prev, prev + luma.cols, prev2);
    std::copy(in, in + luma.cols, prev);
  }
}

}  // namespace vigil::detect
