#pragma once
// Named parameters of the detectors: the paper's adaptation constants (§5) and a small registry
// through which a method's base parameters can be overridden by name (the sweep of
// docs/EVALUATION.md). Every value carries its unit and its source.

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace vigil::detect {

// The five map-based adaptations of §5; each can be switched off alone (ablation).
struct AdaptationSwitches {
  bool motion_threshold = true;  // per-pixel motion threshold from distance, at most +-10 %
  bool blur = true;              // horizontal motion blur whose length falls with distance
  bool min_area = true;          // minimum region of 30 m^2
  bool growth = true;            // growth rate within mu +- 6 sigma
  bool fri = true;               // final verification by the fire risk index at the region's foot
  static AdaptationSwitches none() { return {false, false, false, false, false}; }
  bool any() const { return motion_threshold || blur || min_area || growth || fri; }
};

namespace paper {
// §5: thresholds are scaled by at most 10 %: near pixels less sensitive, far pixels more.
inline constexpr double kThresholdScaleMax = 0.10;
// §5: the smallest smoke region worth an alarm, as min coverage x pixel count.
inline constexpr double kMinRegionArea_m2 = 30.0;
// §5: frontal area rate of spread in the first 3 minutes, mean and standard deviation, and the
// accepted interval mu +- 6 sigma.
inline constexpr double kGrowthMean_m2_s = 16.04;
inline constexpr double kGrowthSigma_m2_s = 76.33;
inline constexpr double kGrowthSigmas = 6.0;
}  // namespace paper

// Tunable numbers by name (a method's base parameters, the adaptations' parameters), for
// overrides from the command line and the sweep.
class ParamTable {
 public:
  void add(std::string name, double* value) { entries_.emplace_back(std::move(name), value); }
  // Throws std::invalid_argument naming the parameter and the known names.
  void set(const std::string& name, double value);
  void apply(const std::map<std::string, double>& overrides);
  std::vector<std::pair<std::string, double>> values() const;

 private:
  std::vector<std::pair<std::string, double*>> entries_;
};

// Our choices for the free parts of the adaptations (ALGORITHMS.md A.5 [SUG]).
struct AdaptationParams {
  // Longest horizontal blur, px (A.5 [SUG]). The length is the span in pixels of a sway of
  // vegetation, L = A f / D for a sway amplitude A at distance D with the preset's focal length f
  // (our choice): the jitter the blur is there to average out has a size in metres, so its size
  // in pixels is set by the distance and the lens, not by the preset's own nearest ground. A.5
  // suggests L = L_max D_ref / D with D_ref the nearest 5 % of the preset's ground distances,
  // which matches on a preset whose ground starts near the mast (D_ref 73-85 m on the suite's
  // generated terrain, f = 1423 px: A = 0.46-0.54 m), but blurs a preset whose nearest ground is
  // 1.3 km (the real tile's) by 5 px at 3.5 km, wiping out a plume 4 px wide there. The quantile
  // rule stays for maps without a focal length.
  double blur_max_px = 9.0;
  double blur_sway_amplitude_m = 0.5;
  double blur_reference_quantile = 0.05;
  // Pixels within edge_radius_px of an edge of the maps (a change of class between sky, ground
  // and water, or a jump of ground distance by more than edge_distance_ratio) keep the unscaled
  // threshold where A.5.1 would lower it; raising it near the mast stays (our choice). Such a
  // pixel mixes two surfaces whose brightness changes apart (a crest against a brightening sky,
  // a near ridge in front of far haze), and the 3x3 pre-filter and the 1-px sway of the mast
  // move the edge across it: its changes are not the faint distant motion that the lower
  // threshold is for. 2 px: the pre-filter's reach plus one pixel of sway; 1.5: a ridge's crest
  // against the land behind it, not the few-% steps of the ray-cast over a slope. Pooled over
  // seeds 1-4 (docs/EVALUATION_HISTORY.md): Method 3 adaptive cd 0.535 -> 0.546, fa 0.021 -> 0.016.
  double edge_radius_px = 2.0;
  double edge_distance_ratio = 1.5;
  // With the motion adaptation, the thin-change test's box (CollinsParams::thin_width_px, Method
  // 3) is this wide, px, on pixels whose ground lies far_thin_box_from_m away or more (our
  // choice, twenty-third pass, docs/EVALUATION.md): a far plume in calm air is wider than the
  // base box there, and its change cancels in the box's mean; nearer, the wide box takes in the
  // glitter along a shore and more of the land's slow changes. 23 px from 8 km: the best
  // Method 3 adaptive MCC over seeds 1-4 of a grid of 15-31 px and 6-12 km (twenty-fourth pass:
  // 0.757, cd 0.759 at fa 0.0013, against 0.746 at the twenty-third pass's 19 px from 10 km),
  // every Method 3 target kept on seed 1 and seeds 1-4; from 7 km or nearer the glitter along
  // the shores raises 47-57 false-alarm frames. Checked on the held-out seeds 5-8 after the
  // choice: cd 0.684 -> 0.689, MCC 0.693 -> 0.696.
  double far_thin_box_px = 23.0;
  double far_thin_box_from_m = 8000.0;
  // With the motion adaptation, Method 3's growth test (Method3Params::growth_span_s, 8 s)
  // compares with the region this many seconds ago, s, for a track whose lowest ground point
  // lies on the same far ground (our choice, twenty-fourth pass, docs/EVALUATION.md; 0 = the
  // base span everywhere): far away a plume adds its pixels more slowly, and 8 s of a young
  // far plume held its first alarm back. 5 s: of 3, 4 and 5 s (seeds 1-4, adaptive MCC 0.761,
  // 0.760, 0.759; 0.757 at 8 s) the shortest that raises no false-alarm frame; at 3 and 4 s
  // seed 1's glitter at 9.4 km raises 3 frames, at the edge of that seed's allowance.
  double far_growth_span_s = 5.0;
  // With the motion adaptation, Method 3's background learns more slowly with the distance (our
  // choice, twenty-fifth pass, docs/EVALUATION.md): its time constant, 1 / (1 - alpha) frames
  // (20 at Method 3's 0.95), is D / slow_background_from_m times longer on ground D away, from
  // 1x up to slow_background_max. A plume D away adds its pixels at a rate ~ 1/D, and each of
  // its new pixels brightens over ~D / v seconds as the smoke's edge crosses it; where the
  // background follows that brightening within the threshold, its lag (the brightening's rate
  // times the time constant) never shows. Scaled in proportion to D, the lag of a far plume's
  // edge is what a near one's is. 4 km, 2.5x (50 frames, alpha 0.98 from 10 km on): the best
  // Method 3 adaptive MCC over seeds 1-4 of a grid of starts 2-10 km and caps 2-3x, in
  // proportion or as one step, with far_report_frame 2 (0.770; cd 0.773, fa 0.0007, against
  // 0.759, 0.762, 0.0013 without), every Method 3 target kept on seed 1 and seeds 1-4. The
  // false alarms are fragile in these numbers: with both guards below, at 2x seed 3's shadow
  // band comes back (6 frames) and at 3x seed 1's far land, where cloud shadows leave it,
  // raises 9 (3 allowed); without the guards, 12-26 at 2-3x.
  // The sky keeps the base (clouds pass). On land only, not on water too, seed 1 raises 8
  // false-alarm frames, not 2.
  double slow_background_from_m = 4000.0;
  double slow_background_max = 2.5;
  // With the motion adaptation, the slower far background has two guards (our choice,
  // twenty-fifth pass). With it, far patches of 2-8 px at the edges of cloud shadows that
  // leave the land raise alarms (seed 1, which allows 3 false-alarm frames: 6-11):
  // - An alarm Method 3 raises on the far ground is reported from its second frame: on its
  //   first, Method 3's withdrawal of a region stuck in place (Verdict::withdraw) has not yet
  //   had its look, and patches that flicker between 2 and 4-8 px are withdrawn there. Every
  //   far plume's first alarm comes a frame later (seeds 1-4: cd 0.777 -> 0.773). 1 = at once.
  // - On the far ground a raised alarm whose region fails Method 3's context (it no longer
  //   lifts the land: a shadow's edge that darkens again) is released at once, not after the
  //   10 failing frames (kReleaseFrames) a raised alarm otherwise rides out. Over seeds 1-4,
  //   of the alarm regions on far ground that are on smoke, 3191 pass the context and none
  //   fails it; of those off smoke, 9 fail it. Seed 1's shadow edge (clear21, 9 frames) goes
  //   and no smoke frame is lost. 0 = off.
  double far_report_frame = 2.0;
  double far_context_release = 1.0;
  // With the motion adaptation, Method 3's height rule (Method3Params::min_height_px, 3 px)
  // asks this many pixels on the far ground, for raising an alarm and for keeping it (our
  // choice, twenty-fifth pass): 8 km away or more a plume in calm air spreads into a layer
  // 1-2 px high, and the rule, there for the edges that mast shake shifts and for glitter lines,
  // released its alarm while the smoke was still there (seed 4's smoke05, 12.3 km: 29 frames).
  // Seeds 1-4, Method 3 adaptive: cd 0.773 -> 0.784, MCC 0.770 -> 0.779, no false-alarm frame
  // more (1 px: the same). Held out, seeds 5-8: cd 0.710 -> 0.725, 64 -> 66 sequences, MCC
  // 0.715 -> 0.725, and seed 6's clear18 holds its false alarm 12 frames longer (13 -> 25).
  // 0 = the method's minimum everywhere.
  double far_min_height_px = 2.0;
  // With the min-area rule, the method's pixel minimum for a candidate gives way to the 30 m^2
  // minimum where that admits smaller regions (§5: "a threshold, defined by the number of
  // pixels" is replaced by one in metres): a candidate of fewer pixels than the method's minimum
  // is kept when its conservative area reaches 30 m^2, down to this floor, px, unless a pixel of
  // it lies within edge_radius_px of an edge of the maps. Beyond ~7 km a 30 m^2 plume is 1 px,
  // and the suite's plumes there are 4-5 px wide with only their core above the threshold,
  // which the methods' 6-px minimum drops. 2 px: the smallest component the segmentation keeps
  // (candidates_of drops single pixels as specks), so in effect no pixel floor, as in §5 (our
  // choice: Method 3 pooled over seeds 1-4, cd 0.564 at 4, 0.577 at 3, 0.585 at 2, fa 0.006 at
  // each, with the flip rule of Method 3's dynamics, Track::returned; before that rule, fa was
  // 0.012 at 4 and 0.013 at 3, docs/EVALUATION_HISTORY.md).
  double candidate_floor_px = 2.0;
  // With the min-area rule, a region passes it when its track's regions have measured 30 m^2
  // or more, in this frame or an earlier one (our choice, thirty-fifth pass, docs/EVALUATION.md;
  // 0 = each frame's own area, as §5 states the rule): smoke does not shrink while it is being
  // confirmed, but the segmented region of a near plume, read at its nearest pixel's coverage,
  // hovers about 30 m^2 as the segmentation takes in and drops its faint edge pixels, and one
  // frame under 30 m^2 restarts the consecutive passes an alarm needs. Seed 35's smoke00, 1.1
  // km away: 53-54 px of 0.58 m^2, 31 m^2 on frames 28-30 and 29 m^2 on frame 31; Method 1
  // adaptive found it in no frame (standard 21), with this rule in 17.
  double min_area_of_track = 1.0;
  // A region with no ground pixel (all sky, or beyond the DEM) that stands on another region,
  // the piece below it, is measured as that piece's smoke (measure_sky_pieces, placement.hpp;
  // our choice, thirty-sixth pass, docs/EVALUATION.md; 0 = such a region has no area and no
  // risk and fails the rules, as until then). A near plume leaning over a skyline is segmented
  // in two: its base on the land and its body against the sky, which the §5 area counts at the
  // ground's smallest coverage when both lie in one region (measure_region). Seed 39's smoke08,
  // 0.9 km away: a base of 60-75 px of 0.4 m^2 (24-29 m^2) under a body of up to 300 px;
  // Method 3 adaptive found it in no frame (standard 69).
  double sky_piece_measure = 1.0;
  // With the min-area rule, a piece that lends its measure to the sky pieces standing on it and
  // those pieces count as one plume: each reads the sum of their areas, §5's min coverage times
  // the pixel count over their union (plume_areas_m2, placement.hpp; our choice, forty-sixth
  // pass, docs/EVALUATION.md; 0 = each its own area, as until then). The segmentation splits a
  // near plume at the skyline, and the base alone can stay under 30 m^2 while the body is over
  // it: seed 85's smoke01, 1.1 km away, a base of 9-33 px at 0.5 m^2 (5-17 m^2) under a body of
  // up to 180 px; Method 1 adaptive raised its first alarm at frame 54 (standard 29), with this 40.
  double plume_piece_area = 1.0;
  // A region with no ground pixel and no piece below it that stands on the skyline, terrain
  // within this many pixels below some column's lowest pixel (down through sky), is smoke
  // rising from it or from behind it, and is measured at the skyline (measure_on_skyline,
  // placement.hpp; our choice, forty-fifth pass, docs/EVALUATION.md; 0 = such a region has no area
  // and no risk and fails the rules, as until then). Seed 85's smoke13, 1.1 km away, is segmented
  // against the sky alone once it has risen: Method 1 adaptive found it in no frame (standard 88),
  // with this in 93. 8 px: the skyline's pixels are where the threshold is not lowered
  // (edge_radius_px) and a faint plume's lowest pixels above it are often not segmented; on
  // seed 85's two such plumes 3 px found one, 8 and 24 px both.
  double skyline_foot_gap_px = 8.0;
  // With the FRI rule, a region mostly on water whose foot is off the land reads the risk of the
  // land below it, down its columns through the water (land_below_water, placement.hpp), where that
  // land lies no farther below the foot than half the region's height (24 px at most) and this far,
  // m at the land's distance (our choice, thirty-seventh pass, docs/EVALUATION.md; 0 = the foot's
  // own 2 px only, as until then). A plume rising from a crest in front of a lake far behind is
  // seen against the water, and its faint base lifts off the crest as the background learns it:
  // seed 45's smoke01, 1.3 km away in front of a lake 8-10 km away, its region 13-22 rows tall, its
  // foot 3-7 px (3-7 m) above the crest; Method 1 adaptive found it in no frame (standard 27). In
  // metres, since glitter on the far lake lies as many pixels above a near crest (seed 1's clear22:
  // 13 px above one 1.1 km away, 10.1 m); with no height limit, at 20 m Method 3 adaptive's fa on
  // seeds 1-2 went 0.001 -> 0.009. Half the height: glitter 3 px tall 20 px above a crest 0.6 km
  // away (seed 18's clear22: 23 more false-alarm frames with no height limit) and Method 2's bins
  // of glitter 4 px tall 4 px above one 1 km away (seed 14's clear19: 86 more with the whole
  // height). The land so found does not count as the track standing on land (Track::stood_on_land):
  // glitter tracks above a crest would settle there and pass the rule ever after.
  double water_foot_lift_max_m = 10.0;
  // Growth is measured over at least this span, s, so that 1-fps segmentation noise of a few
  // pixels is not read as a burst (our choice).
  double growth_window_s = 5.0;
  // With the growth rule, its lower side (our choice): smoke rising or drifting at
  // smoke_speed_min_m_s or more moves its region's outline by still_outline_cells of the
  // method's cells (pixels; Method 2's bins) within cells x cell size x D / f / speed seconds, D
  // the region's median distance and f the focal length. A raised alarm whose region has kept
  // its box and pixel count that long is released: it is a patch of lasting change, not smoke
  // (the paper's interval mu +- 6 sigma admits no growth at all). 0.5 m/s: a plume's slowest
  // rise in the suite (docs/SIMULATOR.md), below the 1-3 m/s of a light breeze. 8 cells: a
  // lasting plume's segmented region holds still while its faint body is learnt into the
  // background, so the outline is not the plume's. At 2 cells (the sixth pass) the release no
  // longer removes one false-alarm frame of the full adaptive variants on seeds 1-8 and costs cd
  // (Method 3 seeds 1-4 0.010, Method 1 seeds 5-8 0.017); at 4 it still costs Method 1 seeds 5-8
  // 0.010; at 8 nothing (docs/EVALUATION.md). Those grids read the held time over a track's last
  // 32 observations (Track::kHistory), so the release acted only within 2.8 km; counted over the
  // whole run (fortieth pass) 8 cells serve Methods 2 and 3, while Method 1 reads its own
  // (Method1Params::still_outline_cells: no release; docs/DETECTORS.md). A 4.6-km patch is
  // released after 52 s, a 12-km one after 135 s. Without a focal length in the maps, no release.
  double still_outline_cells = 8.0;
  double smoke_speed_min_m_s = 0.5;
  // A region is kept when its foot FRI is at least this; fri_class() fifths, so 0.2 is the start
  // of "low": only (nearly) risk-free ground such as water and bare rock is rejected (our choice:
  // the paper gives no value; "moderate" would silence whole wet days).
  double fri_min = 0.2;

  // Every number above by its name, for the adaptive variant's overrides (`vigil eval --adapt`).
  ParamTable table();
};

}  // namespace vigil::detect
