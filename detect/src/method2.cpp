// Method 2, Fernández-Berni, Carmona-Galán, Carranza-González, "A vision-based monitoring system
// for very early automatic detection of forest fires", FIVA 2008 (ALGORITHMS.md A.2): binning,
// the blue channel against a reference, persistence, a growth constraint and a limit on the
// number of connected components. No input blur in the adaptive variant (§5, as in the paper).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "method_base.hpp"
#include "methods_internal.hpp"

namespace vigil::detect {
namespace {

struct Method2Params {
  // Our choice: 4x4-pixel bins. The paper's sensor binned a low-resolution image; on 1080p mast
  // frames a plume at 10 km is only a few pixels wide and larger bins dilute it below the noise.
  double bin_px = 4;
  double reference_alpha = 0.95;  // reference update per evaluation, inactive bins only (A.2)
  // Active: the bin's blue mean above the reference by this many grey levels; 4, chosen by the
  // sweep pooled over seeds 1-4 (docs/EVALUATION.md; A.2 suggests 6, which seed 1 alone chose).
  double blue_rise_grey = 4;
  double persistence_s = 5;  // a bin must stay active this long (A.2: P = 5 s)
  // Growth between an evaluation and the one growth_window_s earlier: 0 <= dA <= 50 % + 2 bins.
  double growth_window_s = 5, growth_fraction_max = 0.5, growth_bins_extra = 2;
  // Real incipient smoke is a few compact blobs. The limit tells a scene-wide change from smoke.
  // Our choice: the adaptive variant judges it, and the illumination test below, on bins kept at
  // the base threshold (blue_rise_grey unscaled) with their own reference, as the standard
  // variant keeps them. The lowered far thresholds (§5, -10 %) add candidates, not components:
  // counted at the scaled thresholds, or among scaled-persistent bins whose reference those
  // thresholds had held back, a far horizon band's extra bins pushed the count over the limit
  // and hid near plumes (docs/EVALUATION_HISTORY.md).
  double components_max = 3;
  double active_fraction_max = 0.2;  // more than 20 % of the image active: illumination
  double min_bins = 2;
  // A raised alarm whose bins no longer grow (the growth constraint's low side fails) is kept
  // while the components pass and it passed in the frame before (Verdict::keep; our choice,
  // forty-seventh pass, both variants, docs/EVALUATION.md; 0 = off): a lasting plume thins from
  // its edges and its outer bins fall back under the blue rise. Seed 5's smoke00 (0.7 km) shrinks
  // from 1536 to 640 px in the 36 s after its raise, and ten such frames released it. Not on a
  // burst (the constraint's high side: seed 68's clear16, a far patch whose bins grow 6-fold in
  // 3 s), nor to bridge a broken run (seed 82's clear22, a cloud shadow's 20 000-px region whose
  // components pass and fail by turns).
  double keep_without_growth = 1;

  ParamTable table() {
    ParamTable t;
    t.add("bin_px", &bin_px);
    t.add("reference_alpha", &reference_alpha);
    t.add("blue_rise", &blue_rise_grey);
    t.add("persistence_s", &persistence_s);
    t.add("growth_fraction_max", &growth_fraction_max);
    t.add("components_max", &components_max);
    t.add("min_bins", &min_bins);
    t.add("keep_without_growth", &keep_without_growth);
    return t;
  }
};

// Per bin: the reference (A.2) and how long the bin has been active, at one threshold map.
struct BinState {
  cv::Mat1f threshold_grey;  // per bin: the blue rise that makes it active, computed once
  cv::Mat1f reference;
  // Seconds since the bin became active; -infinity while it is not. A duration, not a time: a
  // Unix time in float is good to 2 minutes, and even the time since the first frame would lose
  // the seconds after a few months of running.
  cv::Mat1f active_for_s;
  cv::Mat1b persistent;
  int active_bins = 0;

  // One evaluation, dt_s after the previous one: a bin is active when its blue mean rises above
  // the reference by its threshold; inactive bins update the reference; active ones persist
  // after persistence_s.
  void update(const cv::Mat1b& binned, float alpha, float persistence_s, float dt_s) {
    if (reference.empty()) {
      binned.convertTo(reference, CV_32F);
      active_for_s = cv::Mat1f(binned.size(), -INFINITY);
    }
    persistent.create(binned.size());
    // Locals: the stores through uint8_t pointers could alias members, and stop vectorisation.
    const int cols = binned.cols;
    int active = 0;
    for (int v = 0; v < binned.rows; ++v) {
      const std::uint8_t* blue = binned.ptr<std::uint8_t>(v);
      const float* threshold = threshold_grey.ptr<float>(v);
      float* ref = reference.ptr<float>(v);
      float* age = active_for_s.ptr<float>(v);
      std::uint8_t* out = persistent.ptr<std::uint8_t>(v);
      // Branch-free, so that the compiler vectorises it: the loop runs over every bin, twice in
      // the adaptive variant.
      for (int u = 0; u < cols; ++u) {
        const float b = blue[u], r = ref[u];
        const float followed = alpha * r + (1 - alpha) * b;
        const float older = std::max(age[u] + dt_s, 0.0f);  // 0 for a bin active from now
        const bool is_active = b - r > threshold[u];
        active += is_active;
        age[u] = is_active ? older : -INFINITY;
        ref[u] = is_active ? r : followed;
        out[u] = std::uint8_t(-std::uint8_t(age[u] >= persistence_s));  // never while inactive
      }
    }
    active_bins = active;
  }
};

class Method2 final : public MethodBase {
 public:
  Method2(const DetectorConfig& config, const SceneMaps& maps, const Method2Params& p)
      : MethodBase(config, maps, false, bin_of(p)), p_(p), bin_(bin_of(p)) {}

 private:
  // The bin's side, px: the method's cell (MethodBase's cell_px).
  static int bin_of(const Method2Params& p) { return std::max(1, int(p.bin_px)); }

  std::vector<Candidate> find_candidates(const FrameInput& in) override {
    const cv::Size bins(in.bgr.cols / bin_, in.bgr.rows / bin_);
    cv::extractChannel(in.bgr, blue_, 0);
    cv::resize(blue_(cv::Rect(0, 0, bins.width * bin_, bins.height * bin_)), binned_, bins, 0, 0,
               cv::INTER_AREA);
    // Only the adaptive variant's scaled thresholds need the base state kept apart.
    const bool scaled = !threshold_scale().empty();
    if (at_scale_.threshold_grey.empty()) {
      const cv::Mat1f base_threshold(bins, float(p_.blue_rise_grey));
      (scaled ? at_base_ : at_scale_).threshold_grey = base_threshold;
      if (scaled) {
        // The motion threshold's per-pixel scale (§5), averaged over each bin, computed once.
        cv::Mat1f bin_scale;
        cv::resize(threshold_scale()(cv::Rect(0, 0, bins.width * bin_, bins.height * bin_)),
                   bin_scale, bins, 0, 0, cv::INTER_AREA);
        at_scale_.threshold_grey = bin_scale * p_.blue_rise_grey;
      }
    }
    const float dt_s = float(in.dt_s);
    const float alpha = float(p_.reference_alpha), persistence_s = float(p_.persistence_s);
    at_scale_.update(binned_, alpha, persistence_s, dt_s);
    if (scaled) at_base_.update(binned_, alpha, persistence_s, dt_s);
    const BinState& base = scaled ? at_base_ : at_scale_;
    illumination_ = base.active_bins > p_.active_fraction_max * bins.area();
    std::vector<Candidate> cells =
        candidates_of(at_scale_.persistent, int(p_.min_bins), 1, components_scratch_);
    components_ =
        scaled
            ? int(candidates_of(base.persistent, int(p_.min_bins), 1, components_scratch_).size())
            : int(cells.size());
    // Bins back to frame pixels.
    std::vector<Candidate> out;
    for (auto& cell : cells) {
      Candidate c;
      c.bbox = cv::Rect(cell.bbox.x * bin_, cell.bbox.y * bin_, cell.bbox.width * bin_,
                        cell.bbox.height * bin_);
      cv::resize(cell.mask, c.mask, c.bbox.size(), 0, 0, cv::INTER_NEAREST);
      c.pixel_count = cell.pixel_count * bin_ * bin_;
      out.push_back(std::move(c));
    }
    return out;
  }

  Verdict judge(const Candidate& c, const Track& track, const FrameInput& in) override {
    Verdict v;
    v.stages = stage::motion | stage::blue | stage::persistence;
    const double bins_now = double(c.pixel_count) / (bin_ * bin_);
    const Observation* before = track.before(in.t_s, p_.growth_window_s);
    bool growth_ok = false, no_burst = false;
    if (before) {
      const double bins_before = double(before->pixel_count) / (bin_ * bin_);
      const double growth = bins_now - bins_before;
      no_burst = growth <= p_.growth_fraction_max * bins_before + p_.growth_bins_extra;
      growth_ok = growth >= 0 && no_burst;
    }
    const bool components_ok =
        !illumination_ && components_ >= 1 && components_ <= p_.components_max;
    v.stages |= (growth_ok ? stage::bin_growth : 0) | (components_ok ? stage::components : 0);
    v.pass = growth_ok && components_ok;
    if (p_.keep_without_growth > 0)
      v.keep = v.pass || (components_ok && no_burst && track.fails == 0);
    v.score = bins_now;
    return v;
  }

  int confirm_frames() const override { return 1; }   // persistence is the confirmation
  bool needs_luma() const override { return false; }  // the blue channel only

  Method2Params p_;
  int bin_;
  cv::Mat1b blue_, binned_;
  BinState at_scale_, at_base_;  // at the (scaled) thresholds; at the base one (adaptive only)
  ComponentScratch components_scratch_;
  bool illumination_ = false;
  int components_ = 0;
};

}  // namespace

std::unique_ptr<Detector> make_method2(const DetectorConfig& config, const SceneMaps& maps) {
  return make_method<Method2, Method2Params>(config, maps);
}

std::vector<std::pair<std::string, double>> method2_parameters(
    const std::map<std::string, double>& overrides) {
  return parameters_of<Method2Params>(overrides);
}

}  // namespace vigil::detect
