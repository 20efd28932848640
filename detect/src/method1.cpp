// Method 1, Töreyin, Dedeoğlu, Çetin, "Wavelet based real-time smoke detection in video",
// EUSIPCO 2005 (ALGORITHMS.md A.1): Collins background with adaptive threshold, decrease of the
// spatial wavelet energy, chrominance decrease, boundary flicker (>= 8 fps), convexity, vote.
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <optional>

#include "method_base.hpp"
#include "methods_internal.hpp"
#include "vigil/detect/background.hpp"

namespace vigil::detect {
namespace {

struct Method1Params {
  CollinsParams background;
  double min_pixels = 6;  // our choice: distant smoke is a few pixels (A.1 suggests ~10)
  double merge_gap_px = 3;
  // Regions flatter than this are edges shifted by mast shake or glitter lines (our choice).
  double min_height_px = 3;
  // Step 2: smoke lowers the region's high-frequency energy against the background's, but does
  // not erase it (an opaque object does): low < e_n / e_b < high. ALGORITHMS.md A.1 [SUG] gives
  // 0.4-0.9; our lower bound is 0.15 because JPEG and haze already smooth distant texture. The
  // upper bound 1.8 was chosen by the sweep pooled over seeds 1-4 (docs/EVALUATION.md): the
  // suite's young plumes are a few pixels wide, and their own edges and turbulence raise the
  // energy of the region more than their translucency lowers it, so the clue keeps only rejecting
  // regions whose texture rises sharply (edges shifted in, objects moving across texture). The
  // grid stops below 2 (our choice): a bound that lets the texture double no longer tests it.
  double energy_ratio_low = 0.15, energy_ratio_high = 1.8;
  // Below this background energy per 2x2 block (grey^2) the region is flat (sky, distant haze):
  // the clue is undecided and counts half. Our choice: on the suite's hazy far terrain (~10 per
  // block) a plume's own structure raises the energy, which says nothing about translucency.
  double energy_floor_per_block = 16.0;
  // Where a region has at least this many 2x2 blocks in its interior (a pixel inside its
  // outline, WaveletBlocks::interior), the clue passes too when it passes over those alone (our
  // choice, forty-ninth pass, both variants; Method 3's texture clue reads it the same way): the
  // blocks the outline crosses hold the step from the land to a plume lighter than it, most of
  // the energy of a plume a few pixels wide. Over twelve rendered sets +176 smoke frames in the
  // standard variant (pooled MCC 0.394 -> 0.396) and +195 in the adaptive one, 1 false-alarm
  // frame more (docs/EVALUATION.md).
  double energy_interior_blocks_min = 1;
  // Step 3: mean chroma saturation must fall by at least this (grey levels, |Cb|+|Cr|).
  double chroma_drop = 2.0;
  // Step 4: mean |second temporal difference| / 4 on the boundary, grey levels, at >= 8 fps.
  double flicker_min = 1.5, flicker_min_fps = 8.0;
  // Step 5: at least this many of the 10 lines cross the region once.
  double convex_lines_min = 7;
  // Decision: weights motion 1, energy 2, chroma 1, flicker 1, convexity 1 (A.1 [SUG]); an alarm
  // needs the vote on `confirm_frames` consecutive frames: 6, chosen by the sweep of the standard
  // variant pooled over seeds 1-4 (docs/EVALUATION.md; A.1 suggests ~5 at 1 fps; seed 1 alone
  // chose 3, which on the four seeds raises half again as many false alarms).
  double vote_min = 4;
  // In the adaptive variant, a raised alarm is kept on a vote of this while its region still
  // passes the §5 rules it applies (Verdict::keep_on_rules; our choice, forty-sixth pass,
  // docs/EVALUATION.md; 0 = on vote_min, as the standard variant keeps it). A lasting plume's
  // clues fade as the background learns its body: its vote falls to 3 in frame after frame (the
  // chroma drop or convexity lost), and ten such frames in a row released the alarm while the
  // smoke was still there. A hysteresis, as a detector's keeping threshold below its raising
  // one; without the maps' rules it would keep the standard variant's false alarms as long
  // (with it on in both variants, seeds 1-8 and 85-88 pooled: standard cd 0.337 -> 0.354 at fa
  // 0.054 -> 0.087, MCC 0.342 -> 0.310).
  double keep_vote_min = 3;
  // Before the alarm, a frame on a vote of this (tall and lifting) holds the count of confirming
  // frames where it would reset it, in both variants, where the adaptive variant's rules hold
  // (Verdict::hold; our choice, forty-seventh pass, docs/EVALUATION.md; 0 = off): a far plume's
  // chroma drop flickers about its threshold, its vote is 4 and 3 by turns, and six 4s in a row
  // never came (seed 58's smoke02, 5.5 km: 0 frames in the adaptive variant, 66 in the standard
  // one, whose vote held 6 frames once; with the hold 82 and 68). Six frames on 4 are still asked.
  double hold_vote_min = 3;
  // And a veto: the region must lighten what lies behind it by more than this on average (grey
  // levels), as Method 3's land regions must (its comment gives why). Method 1 has no context to
  // exempt the sky with; no smoke region of the suite was darker than the sky behind it (cd
  // unchanged pooled over four seeds, fa 0.241 -> 0.196 standard, 0.068 -> 0.031 adaptive).
  double lift_min_grey = 0;
  double confirm_frames = 6;
  // With the growth rule (adaptive variant), the cells of its lower side, in place of
  // AdaptationParams::still_outline_cells: 0, no release (our choice, fortieth pass). Method 1's
  // foreground of a lasting plume is its base, where the smoke leaves a fixed source, and the
  // base holds its outline for as long as the plume lasts (seed 6's smoke08, 4.6 km: 5 px for 90
  // frames): at 8 cells seeds 5-8 lose 55 smoke frames, at 16 cells 6, with no false-alarm frame
  // gained on either set (docs/EVALUATION.md).
  double still_outline_cells = 0;

  ParamTable table() {
    ParamTable t;
    add_parameters(t, background);
    t.add("min_pixels", &min_pixels);
    t.add("energy_ratio_low", &energy_ratio_low);
    t.add("energy_ratio_high", &energy_ratio_high);
    t.add("energy_floor", &energy_floor_per_block);
    t.add("energy_interior_blocks_min", &energy_interior_blocks_min);
    t.add("chroma_drop", &chroma_drop);
    t.add("flicker_min", &flicker_min);
    t.add("convex_lines_min", &convex_lines_min);
    t.add("vote_min", &vote_min);
    t.add("keep_vote_min", &keep_vote_min);
    t.add("hold_vote_min", &hold_vote_min);
    t.add("lift_min", &lift_min_grey);
    t.add("min_height_px", &min_height_px);
    t.add("confirm_frames", &confirm_frames);
    t.add("still_outline_cells", &still_outline_cells);
    return t;
  }
};

class Method1 final : public MethodBase {
 public:
  Method1(const DetectorConfig& config, const SceneMaps& maps, const Method1Params& p)
      : MethodBase(config, maps, true), p_(p), background_(p.background) {}

 private:
  std::vector<Candidate> find_candidates(const FrameInput& in) override {
    // Flicker needs I_n, I_n-1 and I_n-2: the background keeps the last two frames, so only the
    // one before them is kept here (taken before the update moves it out).
    if (background_.initialised()) background_.before_previous().copyTo(older_);
    background_.apply(in.luma, threshold_scale(), foreground_);
    if (older_.empty()) older_ = in.luma.clone();
    // The chroma background (half resolution, as the chroma plane) follows the luminance
    // background's update rule: stationary pixels only.
    if (chroma_background_.empty()) in.chroma_saturation.convertTo(chroma_background_, CV_32F);
    cv::resize(foreground_, not_foreground_, in.chroma_saturation.size(), 0, 0, cv::INTER_NEAREST);
    cv::bitwise_not(not_foreground_, not_foreground_);
    cv::accumulateWeighted(in.chroma_saturation, chroma_background_, 1 - p_.background.alpha,
                           not_foreground_);
    return candidates_from(foreground_, int(p_.min_pixels), int(p_.merge_gap_px),
                           components_scratch_);
  }

  // The mean of a half-resolution plane over a region's mask.
  static double half_mean(const cv::Mat& plane, const Candidate& c) {
    const cv::Rect half =
        cv::Rect(c.bbox.x / 2, c.bbox.y / 2, (c.bbox.width + 1) / 2, (c.bbox.height + 1) / 2) &
        cv::Rect(0, 0, plane.cols, plane.rows);
    cv::Mat1b mask;
    cv::resize(c.mask, mask, half.size(), 0, 0, cv::INTER_NEAREST);
    return cv::mean(plane(half), mask)[0];
  }

  // A.1 step 2 over a region's blocks (WaveletBlocks).
  WaveletComparison energies(const Candidate& c, const cv::Mat1b& luma,
                             WaveletBlocks blocks) const {
    return compare_wavelet_energy(luma, background_.background(), c.bbox, c.mask, blocks);
  }
  bool energy_decreases(const std::optional<double>& ratio) const {
    return ratio && *ratio > p_.energy_ratio_low && *ratio < p_.energy_ratio_high;
  }
  // The clue over the region's interior blocks, where it has energy_interior_blocks_min.
  bool interior_energy_decreases(const Candidate& c, const cv::Mat1b& luma) const {
    const WaveletComparison e = energies(c, luma, WaveletBlocks::interior);
    return e.blocks >= p_.energy_interior_blocks_min &&
           energy_decreases(e.ratio(p_.energy_floor_per_block));
  }

  Verdict judge(const Candidate& c, const Track&, const FrameInput& in) override {
    Verdict v;
    v.stages = stage::motion;
    double vote = 1;  // motion
    // Either reading of the texture (over the region's blocks, or inside its outline) passes.
    const std::optional<double> ratio =
        energies(c, in.luma, WaveletBlocks::touching).ratio(p_.energy_floor_per_block);
    const bool decreases = energy_decreases(ratio) || (p_.energy_interior_blocks_min > 0 &&
                                                       interior_energy_decreases(c, in.luma));
    if (decreases) {
      vote += 2;
      v.stages |= stage::energy;
    } else if (!ratio) {
      vote += 1;  // flat background: undecided, half the weight
    }
    const double chroma_now = half_mean(in.chroma_saturation, c);
    const double chroma_bg = half_mean(chroma_background_, c);
    if (chroma_now < chroma_bg - p_.chroma_drop) {
      vote += 1;
      v.stages |= stage::chroma;
    }
    if (in.fps >= p_.flicker_min_fps && boundary_flicker(c, in.luma) > p_.flicker_min) {
      vote += 1;
      v.stages |= stage::flicker;
    }
    if (convex_lines(c.mask) >= p_.convex_lines_min) {
      vote += 1;
      v.stages |= stage::convex;
    }
    v.score = vote;
    const bool tall_and_lifting =
        c.bbox.height >= p_.min_height_px &&
        mean_lift_grey(in.luma, background_.background(), c.bbox, c.mask) > p_.lift_min_grey;
    v.pass = vote >= p_.vote_min && tall_and_lifting;
    if (v.pass) v.stages |= stage::vote;
    v.keep_on_rules = p_.keep_vote_min > 0 && vote >= p_.keep_vote_min && tall_and_lifting;
    v.hold = p_.hold_vote_min > 0 && vote >= p_.hold_vote_min && tall_and_lifting;
    return v;
  }

  // A.1 step 4: high band of the half-band filter {-1/4, 1/2, -1/4} along time, on the region's
  // boundary pixels.
  double boundary_flicker(const Candidate& c, const cv::Mat1b& luma) const {
    cv::Mat1b inner;
    cv::erode(c.mask, inner, cv::Mat());
    double sum = 0;
    int n = 0;
    for (int y = 0; y < c.mask.rows; ++y)
      for (int x = 0; x < c.mask.cols; ++x) {
        if (!c.mask(y, x) || inner(y, x)) continue;
        const int u = c.bbox.x + x, v = c.bbox.y + y;
        sum += std::abs(-0.25 * luma(v, u) + 0.5 * background_.before_previous()(v, u) -
                        0.25 * older_(v, u));
        ++n;
      }
    return n ? sum / n : 0.0;
  }

  int confirm_frames() const override { return int(p_.confirm_frames); }
  bool needs_chroma() const override { return true; }
  double still_outline_cells() const override { return p_.still_outline_cells; }

  Method1Params p_;
  CollinsBackground background_;
  ComponentScratch components_scratch_;
  cv::Mat1b foreground_, not_foreground_, older_;
  cv::Mat1f chroma_background_;
};

}  // namespace

std::unique_ptr<Detector> make_method1(const DetectorConfig& config, const SceneMaps& maps) {
  return make_method<Method1, Method1Params>(config, maps);
}

std::vector<std::pair<std::string, double>> method1_parameters(
    const std::map<std::string, double>& overrides) {
  return parameters_of<Method1Params>(overrides);
}

}  // namespace vigil::detect
