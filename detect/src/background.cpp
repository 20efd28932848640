#include "vigil/detect/background.hpp"

#include "vigil/detect/image_ops.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <opencv2/core/hal/intrin.hpp>
#include <utility>

namespace vigil::detect {
namespace {
// rise_max 0: no limit on the threshold's rise (Collins' form).
constexpr float kNoLimit = 1e30f;
// The thin-change test's threshold in 16-bit fixed point (image_ops.hpp), finer than any update
// it takes.
std::uint16_t to_fixed(float grey) {
  return cv::saturate_cast<std::uint16_t>(grey * kGreyFixedOne);
}

// One box sum of a row: values[x] and then values[x + k] for k = -radius .. radius, k != 0, in
// that order, the box cut at the row's ends (so the sums are the same to the bit whichever path
// computes them).
float box_sum_at(const float* values, int x, int cols, int radius) {
  float sum = values[x];
  for (int k = -radius; k <= radius; ++k)
    if (k != 0 && x + k >= 0 && x + k < cols) sum += values[x + k];
  return sum;
}

// The box sums of two rows, four pixels at a time from `from` while the box lies inside the row
// (x + kRadius < cols), with the radius known to the compiler so that each box is one run of
// loads and adds; returns where it stopped.
template <int kRadius>
int box_sums_inside(const float* a, const float* b, int from, int cols, float* sums_a,
                    float* sums_b) {
#if CV_SIMD128
  for (; from + 4 + kRadius <= cols; from += 4) {
    cv::v_float32x4 sum_a = cv::v_load(a + from), sum_b = cv::v_load(b + from);
    for (int k = -kRadius; k <= kRadius; ++k) {  // unrolled: kRadius is a constant
      if (k == 0) continue;
      sum_a = sum_a + cv::v_load(a + from + k);
      sum_b = sum_b + cv::v_load(b + from + k);
    }
    cv::v_store(sums_a + from, sum_a);
    cv::v_store(sums_b + from, sum_b);
  }
#else
  (void)a, (void)b, (void)cols, (void)sums_a, (void)sums_b;
#endif
  return from;
}

// The box sums of two rows at radius over the pixels [from, to), the box cut at the row's ends.
void box_sums(const float* a, const float* b, int cols, int radius, float* sums_a, float* sums_b,
              int from, int to) {
  int x = from;
  const auto one_at_a_time = [&](int until) {
    for (; x < until; ++x) {
      sums_a[x] = box_sum_at(a, x, cols, radius);
      sums_b[x] = box_sum_at(b, x, cols, radius);
    }
  };
  one_at_a_time(std::min(std::max(radius, from), to));  // the box cut at the row's start
  // The unrolled paths, by radius: the widths the sweep tries (thin_width_px 7 to 21) and the
  // far box's (AdaptationParams::far_thin_box_px, up to 31).
  using Inside = int (*)(const float*, const float*, int, int, float*, float*);
  constexpr Inside kInside[] = {nullptr,
                                nullptr,
                                nullptr,
                                box_sums_inside<3>,
                                box_sums_inside<4>,
                                box_sums_inside<5>,
                                box_sums_inside<6>,
                                box_sums_inside<7>,
                                box_sums_inside<8>,
                                box_sums_inside<9>,
                                box_sums_inside<10>,
                                box_sums_inside<11>,
                                box_sums_inside<12>,
                                box_sums_inside<13>,
                                box_sums_inside<14>,
                                box_sums_inside<15>};
  if (radius < int(std::size(kInside)) && kInside[radius])  // stops 4 px or fewer before `to`
    x = kInside[radius](a, b, x, std::min(cols, to + radius), sums_a, sums_b);
  one_at_a_time(to);
}
}  // namespace

void add_parameters(ParamTable& table, CollinsParams& params) {
  table.add("alpha", &params.alpha);
  table.add("c", &params.c);
  table.add("t0", &params.t0_grey);
  table.add("t_min", &params.t_min_grey);
  table.add("rise_max", &params.rise_max);
  table.add("thin_width_px", &params.thin_width_px);
  table.add("thin_rise_max", &params.thin_rise_max);
}

void CollinsBackground::set_wide_box(ColumnRuns wide, double wide_px) {
  wide_ = std::move(wide);
  wide_radius_ = std::max(int(wide_px) / 2, 0);
}

void CollinsBackground::set_time_scale(ValueRuns scale) {
  time_scale_ = std::move(scale);
}

// Filled again for every row of every frame: the rates as a float plane would cost 8 MB at
// 1080p and put Method 3's detector over its 64 MB; the fill is a few stores per pixel of the
// rows that hold far ground.
const float* CollinsBackground::background_rate_row(int v, int cols) {
  if (std::size_t(v) >= time_scale_.size() || time_scale_[std::size_t(v)].empty()) return nullptr;
  background_rate_.assign(std::size_t(cols), float(1 - params_.alpha));
  for (const ValueRun& run : time_scale_[std::size_t(v)]) {
    const float rate = float((1 - params_.alpha) / std::max(double(run.value), 1.0));
    std::fill(background_rate_.begin() + std::min(run.columns.start, cols),
              background_rate_.begin() + std::min(run.columns.end, cols), rate);
  }
  return background_rate_.data();
}

void CollinsBackground::apply(const cv::Mat1b& luma, const cv::Mat1f& threshold_scale,
                              cv::Mat1b& foreground) {
  foreground.create(luma.size());
  const bool thin = params_.thin_width_px >= 2;
  if (background_.empty() || background_.size() != luma.size()) {
    luma.convertTo(background_, CV_32F);  // B_0 = I_0
    threshold_ = cv::Mat1f(luma.size(), float(params_.t0_grey));
    if (thin) thin_threshold_ = cv::Mat1w(luma.size(), to_fixed(float(params_.t0_grey)));
    previous_ = luma.clone();
    before_previous_ = luma.clone();
    foreground.setTo(0);
    return;
  }
  const double mean_bg = cv::mean(background_)[0];
  const float gain =
      params_.gain_compensation && mean_bg > 1.0 ? float(cv::mean(luma)[0] / mean_bg) : 1.0f;
  if (!threshold_scale.empty()) CV_Assert(threshold_scale.size() == luma.size());
  if (!wide_.empty()) CV_Assert(int(wide_.size()) == luma.rows);
  ones_.resize(std::size_t(luma.cols), 1.0f);  // the scale of every row when none is given
  if (thin)
    apply_rows<true>(luma, threshold_scale, gain, foreground);
  else
    apply_rows<false>(luma, threshold_scale, gain, foreground);
}

void CollinsBackground::thin_change_row(const std::uint8_t* in, const float* bg, const float* th,
                                        const float* scale, float gain, int v, int cols) {
  // h = (I - B) minus its mean over the box's pixels that are not foreground to |I - B| > T
  // (the box cut at the row's ends): their background is held, their I - B is no measure of
  // what the neighbourhood does. A box of foreground only gives h = 0: the first test has it.
  const std::size_t n = std::size_t(cols);
  thin_row_.resize(n);
  masked_.resize(n);
  background_flag_.resize(n);
  box_sum_.resize(n);
  box_count_.resize(n);
  float* __restrict d_row = thin_row_.data();
  float* __restrict masked = masked_.data();
  float* __restrict flag = background_flag_.data();
  int u = 0;
#if CV_SIMD128
  const cv::v_float32x4 v_gain = cv::v_setall_f32(gain), v_one = cv::v_setall_f32(1.0f);
  for (; u + 8 <= cols; u += 8) {
    cv::v_uint32x4 q[2];
    cv::v_expand(cv::v_load_expand(in + u), q[0], q[1]);
    for (int k = 0; k < 2; ++k) {
      const int x = u + 4 * k;
      const cv::v_float32x4 d =
          cv::v_cvt_f32(cv::v_reinterpret_as_s32(q[k])) - v_gain * cv::v_load(bg + x);
      const cv::v_float32x4 background = cv::v_abs(d) <= cv::v_load(th + x) * cv::v_load(scale + x);
      cv::v_store(d_row + x, d);
      cv::v_store(masked + x, d & background);
      cv::v_store(flag + x, v_one & background);
    }
  }
#endif
  for (; u < cols; ++u) {
    const float d = float(in[u]) - gain * bg[u];
    const bool background = std::abs(d) <= th[u] * scale[u];
    d_row[u] = d;
    masked[u] = background ? d : 0.0f;
    flag[u] = background ? 1.0f : 0.0f;
  }
  // The box's sums, each the centre and then its neighbours from left to right (at the row's
  // ends the box is cut).
  const int radius = std::min(int(params_.thin_width_px) / 2, cols - 1);
  float* __restrict sums = box_sum_.data();
  float* __restrict counts = box_count_.data();
  // The base box between the wide box's runs, the wide box on them (each pixel summed once).
  int from = 0;
  if (!wide_.empty())
    for (const cv::Range& run : wide_[std::size_t(v)]) {
      const int start = std::min(run.start, cols), end = std::min(run.end, cols);
      box_sums(masked, flag, cols, radius, sums, counts, from, start);
      box_sums(masked, flag, cols, std::min(wide_radius_, cols - 1), sums, counts, start, end);
      from = end;
    }
  box_sums(masked, flag, cols, radius, sums, counts, from, cols);
  // h: I - B less the box's mean; 0 where the box holds no background pixel.
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 v_zero = cv::v_setzero_f32();
  for (; x + 4 <= cols; x += 4) {
    const cv::v_float32x4 count = cv::v_load(counts + x);
    const cv::v_float32x4 h =
        cv::v_load(d_row + x) - cv::v_load(sums + x) / cv::v_max(count, v_one);
    cv::v_store(d_row + x, cv::v_select(count > v_zero, h, v_zero));
  }
#endif
  for (; x < cols; ++x)
    d_row[x] = counts[x] > 0 ? d_row[x] - sums[x] / std::max(counts[x], 1.0f) : 0.0f;
}

template <bool kThin>
void CollinsBackground::apply_rows(const cv::Mat1b& luma, const cv::Mat1f& threshold_scale,
                                   float gain, cv::Mat1b& foreground) {
  const float a = float(params_.alpha), a_fg = float(params_.alpha_foreground);
  const float c = float(params_.c);
  const float rise = params_.rise_max > 0 ? float(params_.rise_max) : kNoLimit;
  const float thin_rise = params_.thin_rise_max > 0 ? float(params_.thin_rise_max) : kNoLimit;
  const float t_min = float(params_.t_min_grey), t_max = float(params_.t_max_grey);
  const bool three = params_.three_frame;
  for (int v = 0; v < luma.rows; ++v) {
    const std::uint8_t* __restrict in = luma.ptr(v);
    std::uint8_t* __restrict prev = previous_.ptr(v);
    std::uint8_t* __restrict prev2 = before_previous_.ptr(v);
    const float* __restrict scale =
        threshold_scale.empty() ? ones_.data() : threshold_scale.ptr<float>(v);
    float* __restrict bg = background_.ptr<float>(v);
    float* __restrict th = threshold_.ptr<float>(v);
    std::uint8_t* __restrict fg = foreground.ptr(v);
    const float* __restrict bg_rate = background_rate_row(v, luma.cols);
    const float* __restrict h = nullptr;
    std::uint16_t* __restrict thin_th = nullptr;
    if constexpr (kThin) {
      thin_change_row(in, bg, th, scale, gain, v, luma.cols);
      h = thin_row_.data();
      thin_th = thin_threshold_.ptr<std::uint16_t>(v);
    }
    int u = 0;
#if CV_SIMD128
    // Sixteen pixels at a time with OpenCV's universal intrinsics (SSE2 here, NEON on the mast):
    // the same arithmetic as the scalar tail below.
    const cv::v_float32x4 v_gain = cv::v_setall_f32(gain), v_a = cv::v_setall_f32(a);
    const cv::v_float32x4 v_c = cv::v_setall_f32(c), v_rate_t = cv::v_setall_f32(1 - a);
    const cv::v_float32x4 v_rise = cv::v_setall_f32(rise),
                          v_thin_rise = cv::v_setall_f32(thin_rise);
    const cv::v_float32x4 v_rate_bg = cv::v_setall_f32(1 - a),
                          v_rate_fg = cv::v_setall_f32(1 - a_fg);
    const cv::v_float32x4 v_zero = cv::v_setzero_f32();
    const cv::v_float32x4 v_min = cv::v_setall_f32(t_min), v_max = cv::v_setall_f32(t_max);
    const cv::v_float32x4 v_two_frame = three ? v_zero : (v_zero == v_zero);  // all ones
    // T's update where stationary: a T + (1 - a) min(c |d|, rise T), clamped.
    const auto updated_v = [&](cv::v_float32x4 t, cv::v_float32x4 d, cv::v_float32x4 limit) {
      const cv::v_float32x4 target = cv::v_min(v_c * d, limit * t);
      return cv::v_min(cv::v_max(cv::v_muladd(v_rate_t, target, v_a * t), v_min), v_max);
    };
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
    const cv::v_float32x4 v_from_fixed = cv::v_setall_f32(1.0f / kGreyFixedOne),
                          v_to_fixed = cv::v_setall_f32(kGreyFixedOne);
    for (; u + 16 <= luma.cols; u += 16) {
      cv::v_float32x4 i4[4], p1_4[4], p2_4[4], thin4[4];
      cv::v_int32x4 fg4[4];
      widen(in + u, i4);
      widen(prev + u, p1_4);
      widen(prev2 + u, p2_4);
      if constexpr (kThin) {
        cv::v_uint32x4 q[4];
        cv::v_expand(cv::v_load(thin_th + u), q[0], q[1]);
        cv::v_expand(cv::v_load(thin_th + u + 8), q[2], q[3]);
        for (int k = 0; k < 4; ++k)
          thin4[k] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(q[k])) * v_from_fixed;
      }
      for (int k = 0; k < 4; ++k) {
        const int x = u + 4 * k;
        const cv::v_float32x4 i = i4[k], p1 = p1_4[k], p2 = p2_4[k];
        const cv::v_float32x4 b = cv::v_load(bg + x) * v_gain, thr = cv::v_load(th + x);
        const cv::v_float32x4 s = cv::v_load(scale + x);
        const cv::v_float32x4 t = thr * s;
        const cv::v_float32x4 moving =
            (cv::v_absdiff(i, p1) > t) & ((cv::v_absdiff(i, p2) > t) | v_two_frame);
        const cv::v_float32x4 diff = cv::v_absdiff(i, b);
        const cv::v_float32x4 is_fg = diff > t;
        cv::v_float32x4 any_fg = is_fg;
        if constexpr (kThin) {
          const cv::v_float32x4 h_abs = cv::v_abs(cv::v_load(h + x));
          const cv::v_float32x4 thin_thr = thin4[k];
          const cv::v_float32x4 thin_fg = h_abs > thin_thr * s;
          thin4[k] =
              cv::v_select(moving | thin_fg, thin_thr, updated_v(thin_thr, h_abs, v_thin_rise));
          any_fg = any_fg | thin_fg;
        }
        const cv::v_float32x4 rate_bg = bg_rate ? cv::v_load(bg_rate + x) : v_rate_bg;
        const cv::v_float32x4 rate =
            cv::v_select(moving, v_zero, cv::v_select(any_fg, v_rate_fg, rate_bg));
        cv::v_store(bg + x, cv::v_muladd(rate, i - b, b));
        cv::v_store(th + x, cv::v_select(moving | is_fg, thr, updated_v(thr, diff, v_rise)));
        fg4[k] = cv::v_reinterpret_as_s32(any_fg);
      }
      // The lanes' masks (all ones or zero) packed down to 255 or 0 a byte, with saturation.
      cv::v_store(fg + u, cv::v_reinterpret_as_u8(
                              cv::v_pack(cv::v_pack(fg4[0], fg4[1]), cv::v_pack(fg4[2], fg4[3]))));
      if constexpr (kThin) {
        // Back to fixed point, rounded to nearest (even) as cv::saturate_cast is below.
        cv::v_store(thin_th + u, cv::v_pack_u(cv::v_round(thin4[0] * v_to_fixed),
                                              cv::v_round(thin4[1] * v_to_fixed)));
        cv::v_store(thin_th + u + 8, cv::v_pack_u(cv::v_round(thin4[2] * v_to_fixed),
                                                  cv::v_round(thin4[3] * v_to_fixed)));
      }
    }
#endif
    // T's update where stationary, as above.
    const auto updated = [&](float t, float d, float limit) {
      return std::clamp(a * t + (1 - a) * std::min(c * d, limit * t), t_min, t_max);
    };
    for (; u < luma.cols; ++u) {
      const float i = in[u], p1 = prev[u], p2 = prev2[u];
      const float b = gain * bg[u], thr = th[u];
      const float t = thr * scale[u];
      const bool moving = (std::abs(i - p1) > t) && (!three || std::abs(i - p2) > t);
      const float diff = std::abs(i - b);
      const bool is_fg = diff > t;
      bool any_fg = is_fg;
      if constexpr (kThin) {
        const float h_abs = std::abs(h[u]), thin_thr = float(thin_th[u]) * (1.0f / kGreyFixedOne);
        const bool thin_fg = h_abs > thin_thr * scale[u];
        if (!moving && !thin_fg) thin_th[u] = to_fixed(updated(thin_thr, h_abs, thin_rise));
        any_fg = any_fg || thin_fg;
      }
      fg[u] = any_fg ? 255 : 0;
      // Stationary: background follows (slowly where foreground); threshold only where
      // background. Moving: both kept.
      const float rate = moving ? 0.0f : (any_fg ? 1 - a_fg : bg_rate ? bg_rate[u] : 1 - a);
      bg[u] = b + rate * (i - b);
      th[u] = (moving || is_fg) ? thr : updated(thr, diff, rise);
    }
    std::copy(prev, prev + luma.cols, prev2);
    std::copy(in, in + luma.cols, prev);
  }
}

}  // namespace vigil::detect
