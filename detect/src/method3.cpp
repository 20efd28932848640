// Method 3, Jakovčević, Stipaničev, Krstinić, "Visual spatial-context based wildfire smoke
// sensor", Machine Vision and Applications 24(4), 2013 (ALGORITHMS.md A.3): spatial context
// (sky / water / land), slow motion, colour against a smoke colour model, wavelet texture,
// dynamics over frames, fused by the context's rule.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "method_base.hpp"
#include "methods_internal.hpp"
#include "vigil/detect/background.hpp"

namespace vigil::detect {
namespace {

enum Context : std::uint8_t { kLand = 0, kSky = 1, kWater = 2 };

// A region's pixels by context, and the majority.
struct ContextCounts {
  int pixels[3] = {0, 0, 0};  // by Context
  Context majority() const {
    if (pixels[kWater] > pixels[kLand] && pixels[kWater] > pixels[kSky]) return kWater;
    return pixels[kSky] > pixels[kLand] ? kSky : kLand;
  }
};

// The ring the surround test reads (Method3Params::surround_lift_ratio_max), in pixels out from
// a region's box: past the blur of its edge, and within a plume's width at 10 km (our choice).
constexpr int kSurroundInnerPx = 2, kSurroundOuterPx = 8;
// How far, grey, the ring must have darkened below the background for a region to lift the land
// by its change against the ring's (Method3::lifts_land). Our choice: beyond the land's
// frame-to-frame noise (1.3-2.7 grey on the suite), so that a ring whose mean only wanders does
// not count (seed 1's clear21: a 12 x 5-px patch at 10 km, its ring at -1 grey).
constexpr double kDimmedRingGrey = 3.0;
// How much darker than the sky beside it, grey, the land a region covers must lie in the
// background for Method3Params::sky_land_lift_share to ask that the region lighten it. Our
// choice: far land lost in haze is as bright as the sky, and a plume in front of it is darker
// (seed 10's smoke06, a 1.0-km plume against land 28 km away: 10-12 grey below the sky), while the
// near meadow under a cloud's shadow lies 21-69 grey below it (seed 51's clear17, seed 44's
// clear20).
constexpr double kHazedLandMarginGrey = 16.0;
// The margin around a region over which the shift test fits its change, px.
constexpr int kShiftMarginPx = 2;

struct Method3Params {
  // A.3: the slow background. With it the thin-change test (our choice, CollinsParams): a far
  // plume in calm air is a column of a few pixels that comes up through the haze by a grey level
  // or two a frame, which Collins' threshold outruns (seed 3's smoke14: 9.8 km, 2 px wide). In
  // the change less its mean over a 9-px row box the slow changes of wide areas cancel, and a
  // threshold whose rise is limited to 1.25x itself per update cannot outrun the column. Box and
  // limit from the sweep pooled over seeds 1-4, the box 9 px where the tie-break would take 19
  // (13 when the grid stopped there), which adds glitter along a shore and far more false alarms
  // (docs/EVALUATION.md); limiting the rise of the first test's
  // threshold instead finds as much smoke and raises an alarm in 1 frame of 7 without smoke
  // (cloud shadows leaving the far land, haze thinning).
  CollinsParams background{.alpha = 0.95,
                           .alpha_foreground = 0.995,
                           .c = 5.0,
                           .t0_grey = 6.0,
                           .t_min_grey = 2.0,
                           .t_max_grey = 60.0,
                           .three_frame = true,
                           .thin_width_px = 9,
                           .thin_rise_max = 1.25};
  // Slow motion (A.3 step 2) on a running mean of the frames, M_n = a M_n-1 + (1 - a) I_n, not on
  // the frames themselves: sensor and JPEG noise, which changes every frame, falls ~2.4x at
  // a = 0.7 (sqrt((1 + a) / (1 - a))), while smoke, which changes over seconds, passes (a 2.8-s
  // time constant at 1 fps). The Collins thresholds settle lower, and their floor (t_min) comes
  // down with them. Both chosen by the sweep of the standard variant pooled over seeds 1-4
  // (docs/EVALUATION.md): a 0.7, t_min 2 grey (seed 1 alone chose a 0.5); without the mean
  // (a 0) the sweep keeps A.1's floor of 3.
  double input_alpha = 0.7;
  double min_pixels = 6;
  double merge_gap_px = 3;
  // Colour: the fallback smoke model of A.3 [SUG] — greyish and mid-bright: HSI saturation below
  // 0.25, |R - G| and |G - B| below 25, intensity in (80, 230); at least this fraction of the
  // region's pixels must match: 0.02, chosen by the sweep pooled over seeds 1-4
  // (docs/EVALUATION.md; tied with 0.05 and more cd), since haze and translucency leave most plume
  // pixels tinted by what lies behind (0.2 until the tenth pass, 0.05 until the twelfth). A few
  // matching pixels still tell smoke from what has none: without the clue, at 0, the tenth pass
  // saw three times the false alarms.
  double colour_fraction_min = 0.02;
  // The channel spread |R - G|, |G - B| is 30, not A.3's 25: a young plume over green land keeps
  // the land's tint (|G - B| 25-38 grey on seeds 1-4), and saturation below 0.25 already asks for
  // grey. Swept on the standard variant pooled over seeds 1-4 (docs/EVALUATION.md, the
  // twenty-seventh pass): 30-45 tie, 40 and 45 with the most cd; we take 30, the tie nearest the
  // published value, because the dark green of near land is within 40 of grey too (on the held-out
  // seed 7 a hill's edge then raises 104 false-alarm frames, at 30 none).
  double saturation_max = 0.25, channel_spread_max = 30, intensity_min = 80, intensity_max = 230;
  // Texture: e_n / e_b below this (A.1 energy decrease: 0.9). 1.8 by the sweep pooled over seeds
  // 1-4 (docs/EVALUATION.md) and our choice among its ties: 2.5, 4 and no bound score within
  // its tie margin (MCC 0.548-0.549 against 0.545), but a bound above 2 lets a region's texture
  // double and no longer tests what the clue is for. Flat backgrounds (sky, distant haze, below
  // 16 grey^2 per 2x2 block as in Method 1) are undecided and pass, as the texture clue carries
  // no information there.
  double energy_ratio_max = 1.8, energy_floor_per_block = 16.0;
  // Where a region has at least this many 2x2 blocks in its interior (a pixel inside its
  // outline, WaveletBlocks::interior), the clue passes too when it passes over those alone (our
  // choice, forty-ninth pass, both variants): the blocks its outline crosses hold the step from
  // the land to a plume lighter than it, and a plume a few pixels wide, whose step is most of the
  // energy there, fails the clue however translucent it is. Seed 6's smoke08 (4.6 km, a 4-12 x
  // 4-6-px region, e_n / e_b 1.8-3.0 from frame 20 to 58) is raised at frame 52 (adaptive; 75
  // before) and 50 (standard; 59). Blocks merely wholly inside the mask (tried, forty-eighth
  // pass) let a 9 x 2-px far patch through (seed 92's clear19), which has no interior; read over
  // the interior alone the clue lost two cloud-shadow tests' plumes (test_methods), which pass
  // over the whole region: either reading suffices.
  double energy_interior_blocks_min = 1;
  // Dynamics over the last observations: area not shrinking below 90 % in at least 3 of the last
  // 4 steps, centroid not sinking by more than 2 px, top not sinking by more than 1 px.
  double dynamics_steps = 4, dynamics_growing_min = 3;
  double shrink_tolerance = 0.9, centroid_sink_px = 2, top_sink_px = 1;
  // Over the same span the base must not sink either: smoke rises from a fixed source, while a
  // cloud shadow's edge sweeps across the terrain (our choice).
  double bottom_sink_px = 2;
  // ... nor move away: the box then and the box now overlap by at least half of the smaller one
  // (a plume grows in place; shadows and clouds translate). Relative to the smaller box, not to
  // the earlier one: a faint plume's segmentation is often a fragment of what it was, still in
  // place (our choice; +0.009 to +0.019 cd, no added false alarm, docs/EVALUATION_HISTORY.md).
  double stay_fraction_min = 0.5;
  // ... and, against a region this long ago, more pixels or a higher top: a plume grows or rises,
  // a stuck background patch does not (our choice; 8 s is ~1 px of growth at 10 km; on the far
  // ground of the adaptive variants AdaptationParams::far_growth_span_s, 5 s).
  double growth_span_s = 8;
  // A track younger than that passes the test over this shorter span when its region grew in
  // its last steps (young_grown_min, below: every one of them), its top rose over the span and its
  // box now holds the box then (within young_box_slack_px): a young plume grows around its first
  // outline from its first seconds, while a lasting change's edge, which the 8 s are there for,
  // does not keep growing, and a drifting shadow leaves its first outline (our choice; 0 = off).
  // Pooled over seeds 1-4 the first alarms come ~5 frames earlier, cd +0.016 standard and +0.018
  // adaptive, with no added false-alarm frame (docs/EVALUATION_HISTORY.md).
  // The young path reads the last young_steps observations, not dynamics_steps, for all its
  // tests (our choice, both variants): 3 over 2 s, with no slack on the box, an alarm a frame
  // sooner on most plumes (4 over 3 s and 1 px until the twenty-sixth pass). The sweep's grid on
  // the standard variant, seeds 1-4: MCC 0.708 at 4 / 3 s / 1 px, 0.712 at 3 / 2 s / 1 px,
  // 0.711 at 3 / 2 s / 0 px; the tie rule would take 1 px. We take 0, a stated departure: over
  // 2 s a drifting shadow's trailing edge moves by a pixel less than over 3 s, and 1 px lets it
  // pass (the unit test of the drifting patch); on the held-out seeds 5-8 1 px lets glitter
  // through (standard variant: 61 -> 98 false-alarm frames, 69 at 0 px; docs/EVALUATION.md).
  // On water (the maps' context) the young path reads dynamics_steps: glitter next to a shore
  // grows for two steps as often as a plume does (held-out seed 6: 9 false-alarm frames at 3
  // there), and a shore fire's plume waits a frame.
  double young_span_s = 2, young_box_slack_px = 0, young_steps = 3;
  // How many of the steps the young path reads must have added pixels: every one (3, or as many
  // as it reads). 1 and 2 of the 3 steps of 4 observations brought alarms sooner (seeds 1-4,
  // adaptive cd +0.006) for more false alarms, glitter on water (standard variant: 25 -> 37
  // frames; held-out seeds 5-8: 32 -> 53): a stated departure from the sweep's tie rule, which
  // would take 1 (docs/EVALUATION.md).
  double young_grown_min = 3;
  // A region whose box and pixel count have not changed over this many observations is a stuck
  // background patch (the edge of a lasting change, left by a passing shadow), not smoke, which
  // never holds still to the pixel (our choice; found on the false alarms of seed 2, clear17,
  // docs/EVALUATION_HISTORY.md).
  double frozen_steps = 3;
  // ... nor one whose newest outline repeats one of the last dynamics_steps with another between
  // (Track::returned): a patch flipping between two shapes reads as growth every other step
  // (our choice; found on the false alarms of seed 2, clear19, docs/EVALUATION_HISTORY.md).
  double reject_returns = 1;
  // Regions flatter than this are edges shifted by mast shake or glitter lines, not a plume that
  // rises (our choice).
  double min_height_px = 3;
  // Sky candidates must touch land within this many pixels below them (smoke rises from terrain).
  // 3 until the twentieth pass (our choice); the sweep's grid of 3-24 px takes 24 (standard
  // variant, seeds 1-4: MCC 0.640 at 3, 0.708 at 24; docs/EVALUATION.md). The standard
  // variant's context from the image takes distant hazy land for sky, and a far plume's faint
  // base ends above the land it does find. 24 px is the gap placement links a plume's pieces
  // across (kPlumePieceGapPx); beyond 64 clouds pass. The adaptive variant's sky, from the maps,
  // is true sky, and its results do not move.
  double silhouette_gap_px = 24;
  // Water candidates must stand on land: some column's lowest pixel has land within this many
  // pixels below it, as for the sky (our choice): a shore fire's plume is seen against the lake
  // behind it and its faint base is seldom segmented down to the shore. Until the eleventh pass
  // 0, since 3 let glitter along a shore through (seed 2, clear19); the lift, frozen and flip
  // rules added since reject that glitter, and 3 now finds seed 1's and seed 2's shore plumes
  // (pooled over seeds 1-4: cd +0.016, 2 sequences, not one false-alarm frame more;
  // docs/EVALUATION_HISTORY.md).
  double water_foot_gap_px = 3;
  // Land and water regions must be brighter than the background behind them by this much on
  // average (grey levels): smoke scatters daylight and lightens the darker terrain it stands in
  // front of, while a cloud shadow creeping along a valley darkens it (our choice; the
  // shadow-versus-object test of the change-detection literature, e.g. Cucchiara et al. 2003).
  // Sky regions are exempt: grey smoke against bright sky can be darker than the sky. Pooled
  // over four suite seeds: fa 0.042 -> 0.021 standard, 0.031 -> 0.011 adaptive, cd unchanged.
  double lift_min_grey = 0;
  // A region mostly in the sky that has at least this share of its pixels on land must lighten
  // the land it covers, as a land region must (lift_min_grey, with the dimmed ring, lifts_land):
  // its sky part is exempt, its land part is not (our choice; 0 = off). A cloud drifting in over
  // a near meadow is segmented with the shadow it casts below it, one region mostly in the sky
  // whose land part darkens by 6-25 grey (seed 51's clear17, 1 km: the adaptive variant's sky
  // from the maps took a band of cloud and shadow 754 x 89 px for a plume in 48 frames, the
  // standard variant in 13). A plume rising over a skyline lightens the land its base stands
  // in front of. A quarter, not swept: over seeds 1-52 it removes 65 of the adaptive variant's
  // false-alarm frames and 103 of the standard's, and 4 of the standard's smoke frames (seed
  // 25's smoke00), none of the adaptive's (docs/EVALUATION.md, thirty-eighth pass).
  double sky_land_lift_share = 0.25;
  // Smoke lightens the land behind it as one: at the first raise of a track's alarm
  // (Track::raised_before) on a land or water region, the mean of its change over the mean of its
  // change's size (change_coherence; against the ring's change where that dimmed, as lifts_land
  // reads it) must reach this (our choice; 0 = off). An edge of the scene under a change of
  // light, a dark wood's outline as the day dims, changes as much one way as the other and its
  // mean lift stays near 0 while its pixels change by 8-13 grey (seed 47's real-clear26). Not
  // swept: at the first raises of 10 seeds plumes on land read 0.34-1.0, the wood's edges
  // 0.06-0.57; over seeds 1-60 it removes 98 of the adaptive variant's false-alarm frames and 48
  // of the standard's, for 5 and 70 smoke frames (docs/EVALUATION.md, thirty-ninth pass). A
  // raised plume's re-raise is not asked: the background has learnt part of its body, and where
  // the smoke has left, the land darkens (seed 46's smoke07: 0.04).
  double lift_coherence_min = 0.3;
  // Near vegetation sways: where it stands on a skyline or a crest in front of far ground, its
  // silhouette sways over the far pixels above it, which the blur (A.5.2) leaves as they are, and
  // moves up and down where the crest slopes: a band of change 3-5 px tall along the crest that
  // grows, lightens and passes every other clue (seed 59's clear22: a hill 250 m away in front
  // of land 5.8 km away, 106 false-alarm frames in both variants). An alarm is not raised on a
  // region with this share of its pixels or more within the sway's reach of the crest
  // (ParameterMaps::sway_band: the adaptive variant with the blur; our choice, 0 = off). Not
  // swept: at the first raises of 6 seeds, 26 of 40 false alarms lay half or more in the band
  // (reaching the sway's whole span above the crest), 1 of 126 plumes; over seeds 1-60 it
  // removes 149 false-alarm frames, not a smoke frame. A plume rising from behind the crest
  // raises its alarm once it stands above the band.
  double sway_band_share = 0.5;
  // A plume is a local change: the ring around its box (kSurroundInnerPx to kSurroundOuterPx
  // out) must change by less than this share of the region's own lift, if it changes the same
  // way (our choice; 0 = off). Haze thickening along a valley, or the light of a passing cloud,
  // lightens (darkens) the land around the region as well: the region is only where the change
  // first beats the threshold, over darker ground. This is the "light switch" and "time of
  // day" problem of background maintenance (Toyama et al. 1999, Wallflower). It gates the
  // raising of an alarm, as the dynamics do, not its keeping: a raised plume's faint edges fill
  // the ring as it spreads. Chosen by the sweep (docs/EVALUATION.md): 0.1, 0.15 and 0.2 tie,
  // and we keep the middle. Pooled over seeds 1-4, at 2 confirming frames, the false-alarm
  // frames of the standard variant fall from 50 to 11 and those of the adaptive one from 61 to
  // 16, not one smoke frame lost; at 1 frame the standard variant's fall from 164 to 39. 0.1
  // again over ten sets (forty-fifth pass): it stops the adaptive variant's far patches at the
  // edges of leaving cloud shadows, raised at 0.13-0.145, and plumes raised in the same band
  // (seed 80's smoke08 at 0.144): pooled cd 0.795 -> 0.788 at fa 0.0087 -> 0.0038, MCC a tie;
  // not kept.
  double surround_lift_ratio_max = 0.15;
  // Under a dimmed ring (kDimmedRingGrey or more below the background: a cloud shadow over the
  // land, or the day dimming) a region that darkens less than its ring by this much or more,
  // grey, lightens the land as smoke does, as lifts_land reads it there, and the surround test
  // does not hold its raise back (our choice, forty-seventh pass; 0 = off, as until then). Seed
  // 86's smoke03, 6.2 km away, darkens by 4-5 grey while the land around it darkens by 8: the
  // adaptive variant raised its alarm at frame 72, once its own change turned positive, the
  // standard variant at 57; now at 38 and 39 (docs/EVALUATION.md). 3 grey, the ring's own
  // dimming threshold, beyond the land's frame-to-frame noise of 1.3-2.7 grey; not swept.
  double dimmed_lift_min_grey = 3;
  // In the adaptive variant, a raised alarm is kept while its region passes the §5 rules even
  // once it no longer lightens the land in the background: the context's other half, where the
  // region stands, is still asked (Verdict::keep_on_rules; our choice, forty-sixth pass,
  // docs/EVALUATION.md; 0 = the lift is asked to keep it, as the standard variant asks). The
  // background learns a lasting plume's body until the region's change is 0 or below: seed 58's
  // smoke15, 6.0 km away, lifts -0.04 to -1.2 grey from frame 83 on and its alarm went at 92, 42
  // of its frames found (standard 84, whose own context calls half its pixels sky); with this
  // 81. On the far ground an alarm still goes once its region stops lifting
  // (AdaptationParams::far_context_release).
  double keep_without_lift = 1;
  // A plume fills what it grows into: an alarm is not raised while the share of its box that
  // the region fills is below this fraction of what it was dynamics_steps - 1 observations
  // back. Glitter on a lake is a speck of a pixel or two that bursts into a scatter of
  // sparkles over a box many times its size, and so passes the growth and rise tests at once
  // (our choice; 0 = off). Seeds 1-4, at the alarms raised: those in smoke sequences kept at
  // least 0.44 of their fill, the glitter of seed 1's clear22 and seed 2's clear19 0.17-0.31.
  // With it the adaptive variant's false-alarm frames fall from 36 to 27 there and from 14 to
  // 13 on the held-out seeds 5-8, not one smoke frame lost; the standard variant's, whose
  // context does not tell water from land, are unchanged (docs/EVALUATION.md).
  double scatter_fill_ratio_min = 0.35;
  // ... and on water (the maps' context: the adaptive variant) it fills at least this share of
  // its box when the alarm is raised. Where a cloud's shadow leaves a lake, a band of it lights
  // up in glitter: a thin strip along the shore with sparkles scattered up the water above it,
  // one region that grows and rises in place and stands on the shore, sparse from its first
  // frame, so that the ratio above does not fall (seed 18's clear16: regions of up to 320 px,
  // half of its raises filling 0.08-0.14 of boxes up to 83 x 50 px; 62 false-alarm frames, 28
  // with the rule). Our choice (0 = off): below the sparsest shore plume at its raise over seeds
  // 1-24, 0.17 (seed 14's smoke06, a plume the wind lays over the lake; the others 0.23 or
  // more); 0.2 takes 20 more false-alarm frames on seeds 17-20 and 7 of that plume's frames
  // (docs/EVALUATION.md, thirty-fourth pass).
  double water_fill_min = 0.15;
  // A plume is a new layer, not the background moved: an alarm is not raised on a region
  // whose change over it and kShiftMarginPx around it a small shift of the background explains
  // to this share or more (shift_explained_share: the least-squares fit of I - B to the
  // background's gradients, as Lucas-Kanade linearises a motion). The stabiliser takes the
  // mast's shake out of the frame as a whole; what it leaves at strong edges, a ridge line
  // against the sky, is a band that grows and rises in place and passes every other clue (seed
  // 3's clear18). It is the displacement test of Elgammal, Harwood and Davis (ECCV 2000), which
  // suppresses foreground that matches the background a pixel or two away, read over a region
  // instead of per pixel (0 = off). Seeds 1-4, at the alarms raised: those in smoke sequences
  // had a share of at most 0.62 (median 0.09), 13 of the ridge bands' 17 alarms 0.69-0.87.
  // Chosen by the sweep (docs/EVALUATION.md: 0.5-0.8 and off tie on MCC, 0.7 has the most cd
  // and then the best MCC). Pooled over seeds 1-4 the adaptive variant's false-alarm frames fall
  // from 27 to 3 and the standard one's from 35 to 25; on the held-out seeds 5-8 the standard
  // one's from 55 to 32; not one smoke frame lost.
  double shift_share_max = 0.7;
  // Standard variant's segmentation (our choice, redone every 60 s): the sky seen from the top
  // (mark_sky_from_top: blue above red by 8 and not below green, or a cloud, mean above 170 with
  // channels within 30; the sky ends after 3 pixels down a column that are neither).
  SkyLikeParams sky;
  double segmentation_period_s = 60;
  // Consecutive passing frames that raise the alarm: 1, chosen by the sweep (docs/EVALUATION.md;
  // pooled over seeds 1-4). Until the sixteenth pass 2: one frame then quadrupled the false
  // alarms, most of them haze and light changes that the surround test now rejects.
  double confirm_frames = 1;

  ParamTable table() {
    ParamTable t;
    add_parameters(t, background);
    t.add("input_alpha", &input_alpha);
    t.add("min_pixels", &min_pixels);
    t.add("colour_fraction_min", &colour_fraction_min);
    t.add("saturation_max", &saturation_max);
    t.add("intensity_min", &intensity_min);
    t.add("channel_spread_max", &channel_spread_max);
    t.add("energy_ratio_max", &energy_ratio_max);
    t.add("energy_interior_blocks_min", &energy_interior_blocks_min);
    t.add("dynamics_growing_min", &dynamics_growing_min);
    t.add("sky_blue_margin", &sky.blue_margin);
    t.add("growth_span_s", &growth_span_s);
    t.add("young_span_s", &young_span_s);
    t.add("young_box_slack_px", &young_box_slack_px);
    t.add("young_steps", &young_steps);
    t.add("young_grown_min", &young_grown_min);
    t.add("min_height_px", &min_height_px);
    t.add("silhouette_gap_px", &silhouette_gap_px);
    t.add("water_foot_gap_px", &water_foot_gap_px);
    t.add("frozen_steps", &frozen_steps);
    t.add("reject_returns", &reject_returns);
    t.add("lift_min", &lift_min_grey);
    t.add("sky_land_lift_share", &sky_land_lift_share);
    t.add("lift_coherence_min", &lift_coherence_min);
    t.add("sway_band_share", &sway_band_share);
    t.add("surround_lift_ratio_max", &surround_lift_ratio_max);
    t.add("dimmed_lift_min", &dimmed_lift_min_grey);
    t.add("keep_without_lift", &keep_without_lift);
    t.add("scatter_fill_ratio_min", &scatter_fill_ratio_min);
    t.add("water_fill_min", &water_fill_min);
    t.add("shift_share_max", &shift_share_max);
    t.add("confirm_frames", &confirm_frames);
    return t;
  }
};

class Method3 final : public MethodBase {
 public:
  Method3(const DetectorConfig& config, const SceneMaps& maps, const Method3Params& p)
      : MethodBase(config, maps, true), p_(p), background_(p.background) {
    if (!(p.input_alpha >= 0 && p.input_alpha < 1))
      throw std::invalid_argument(name() +
                                  ": input_alpha must be in [0, 1) (1 would hold the "
                                  "input at its first frame), not " +
                                  std::to_string(p.input_alpha));
    if (adaptive()) {
      // The context from the maps: no terrain hit (sky, beyond the DEM) = sky; water = water.
      context_ = cv::Mat1b(maps.pixel_class.size());
      for (int v = 0; v < context_.rows; ++v)
        for (int u = 0; u < context_.cols; ++u) {
          const std::uint8_t c = maps.pixel_class(v, u);
          context_(v, u) = c == pixel_class::terrain ? kLand
                           : c == pixel_class::water ? kWater
                                                     : kSky;
        }
      // The motion adaptation widens the thin-change box where the ground is far
      // (AdaptationParams::far_thin_box_px).
      if (!parameter_maps().far_ground.empty())
        background_.set_wide_box(parameter_maps().far_ground, adaptation_params().far_thin_box_px);
      // ... and slows the background's learning with the distance
      // (AdaptationParams::slow_background_from_m).
      background_.set_time_scale(parameter_maps().background_time_scale);
    }
  }

 private:
  // The standard variant's context from the image: per column, sky is the run of sky-like pixels
  // from the top (bluish, or bright and grey as clouds are), ending at the first few pixels in a
  // row that are neither; water is not told from land. Distant hazy ridges look like sky too:
  // the reason the adaptive variant takes the context from the maps.
  void segment(const cv::Mat& bgr) {
    context_.create(bgr.size());
    context_.setTo(kLand);
    mark_sky_from_top(bgr, p_.sky, context_, kSky);
  }

  std::vector<Candidate> find_candidates(const FrameInput& in) override {
    if (!adaptive() && (context_.empty() || in.t_s - segmented_t_s_ >= p_.segmentation_period_s)) {
      segment(in.bgr);
      segmented_t_s_ = in.t_s;
    }
    // The running mean in 1/256 grey, handed on rounded to grey levels as the frames are.
    running_mean_q8(in.luma, 1 - p_.input_alpha, luma_mean_);
    luma_mean_.convertTo(slow_luma_, CV_8U, 1.0 / kGreyFixedOne);
    background_.apply(slow_luma_, threshold_scale(), foreground_);
    return candidates_from(foreground_, int(p_.min_pixels), int(p_.merge_gap_px),
                           components_scratch_);
  }

  double colour_fraction(const Candidate& c, const cv::Mat& bgr) const {
    int match = 0;
    for (int y = 0; y < c.mask.rows; ++y) {
      const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(c.bbox.y + y) + c.bbox.x;
      for (int x = 0; x < c.mask.cols; ++x) {
        if (!c.mask(y, x)) continue;
        const int b = row[x][0], g = row[x][1], r = row[x][2];
        const double intensity = (r + g + b) / 3.0;
        const double saturation = intensity > 0 ? 1.0 - std::min({r, g, b}) / intensity : 0.0;
        match += saturation < p_.saturation_max && std::abs(r - g) < p_.channel_spread_max &&
                 std::abs(g - b) < p_.channel_spread_max && intensity > p_.intensity_min &&
                 intensity < p_.intensity_max;
      }
    }
    return double(match) / std::max(c.pixel_count, 1);
  }

  bool frozen(const Track& track) const {
    return p_.frozen_steps >= 2 && track.still_run().observations >= p_.frozen_steps;
  }

  // A stuck background patch: its outline froze, or came back to an earlier one.
  bool stuck(const Track& track) const {
    return frozen(track) ||
           (p_.reject_returns > 0 && track.returned(std::size_t(p_.dynamics_steps)));
  }

  // Whether the track's lowest ground point lies on the far ground (ParameterMaps::far_ground:
  // the adaptive variants with the motion adaptation).
  bool on_far_ground(const Track& track) const {
    return track.lowest_ground_px && in_runs(parameter_maps().far_ground, *track.lowest_ground_px);
  }

  // The growth test's span for this track: the far one on the far ground
  // (AdaptationParams::far_growth_span_s), the base one elsewhere.
  double growth_span_s(const Track& track) const {
    const double far_span_s = adaptation_params().far_growth_span_s;
    const bool far = far_span_s > 0 && on_far_ground(track);
    return far ? far_span_s : p_.growth_span_s;
  }

  // on_water: the region's context is water (young_steps).
  bool dynamics(const Track& track, bool on_water) const {
    const auto& h = track.history;  // this frame's observation is the newest
    const auto& now = h.back();
    const Observation* span = track.before(now.t_s, growth_span_s(track));
    const bool young = !span && p_.young_span_s > 0;
    const std::size_t steps =
        std::size_t(young && !on_water && p_.young_steps >= 2 ? p_.young_steps : p_.dynamics_steps);
    if (h.size() < steps || stuck(track)) return false;
    int growing = 0, grown = 0;  // steps not shrinking below the tolerance; steps adding pixels
    for (std::size_t k = h.size() - steps + 1; k < h.size(); ++k) {
      growing += h[k].pixel_count >= p_.shrink_tolerance * h[k - 1].pixel_count;
      grown += h[k].pixel_count > h[k - 1].pixel_count;
    }
    const auto& old = h[h.size() - steps];
    bool grew = span && (now.pixel_count > span->pixel_count || now.top_y() < span->top_y());
    if (young) {
      span = track.before(now.t_s, p_.young_span_s);
      const cv::Rect around = grown_by(now.bbox, int(p_.young_box_slack_px));
      grew = span && grown >= std::min(int(p_.young_grown_min), int(steps) - 1) &&
             now.top_y() < span->top_y() && (span->bbox & around) == span->bbox;
    }
    return grew && growing >= p_.dynamics_growing_min - 1 &&
           now.centroid_y <= old.centroid_y + p_.centroid_sink_px &&
           now.top_y() <= old.top_y() + p_.top_sink_px &&
           now.bottom_y() <= span->bottom_y() + p_.bottom_sink_px &&
           (now.bbox & span->bbox).area() >=
               p_.stay_fraction_min * std::min(now.bbox.area(), span->bbox.area());
  }

  // Whether the region's fill of its box fell below scatter_fill_ratio_min of what it was at
  // the start of the dynamics' span (a burst of sparkles).
  bool scattered(const Track& track) const {
    const auto& h = track.history;
    const std::size_t steps = std::size_t(p_.dynamics_steps);
    if (p_.scatter_fill_ratio_min <= 0 || h.size() < steps) return false;
    return h.back().fill() < p_.scatter_fill_ratio_min * h[h.size() - steps].fill();
  }

  // Whether a small shift of the background explains the region's change.
  bool shifted_background(const Candidate& c) const {
    if (p_.shift_share_max <= 0) return false;
    const cv::Rect image(0, 0, slow_luma_.cols, slow_luma_.rows);
    const cv::Rect box = grown_by(c.bbox, kShiftMarginPx) & image;
    cv::Mat1b support(box.size(), std::uint8_t(0));
    c.mask.copyTo(support(c.bbox - box.tl()));
    cv::dilate(support, support, cv::Mat(), {-1, -1}, kShiftMarginPx);
    return shift_explained_share(slow_luma_, background_.background(), box, support) >=
           p_.shift_share_max;
  }

  // The mean change I - B of the ring around box (kSurroundInnerPx to kSurroundOuterPx out).
  double change_around_grey(const cv::Rect& box) const {
    return mean_change_around(slow_luma_, background_.background(), box, kSurroundInnerPx,
                              kSurroundOuterPx);
  }

  // Whether the region lightens the land it stands in front of (lift_min): by its own change, or
  // by more than the land around it has darkened, when that is by kDimmedRingGrey or more. Our
  // choice: a cloud shadow passing over a plume darkens the land and the plume together, and the
  // background, learning slowly, then lies above both; the plume stays lighter than the land
  // around it (seed 6's real-smoke25, 3 km: its ring 6-10 grey below the background, the plume
  // 1-8 grey above the ring). Until the forty-seventh pass such a region changed with its
  // surroundings for the surround test, which kept it from raising an alarm, and this kept
  // raised ones; it now raises too where it darkens dimmed_lift_min_grey less than its ring.
  bool lifts_land(const cv::Rect& box, double lift_grey) const {
    if (lift_grey > p_.lift_min_grey) return true;
    const double around_grey = change_around_grey(box);
    return around_grey <= -kDimmedRingGrey && lift_grey - around_grey > p_.lift_min_grey;
  }

  // Whether a region mostly in the sky lightens the land it covers, where that is at least
  // sky_land_lift_share of its pixels and lies kHazedLandMarginGrey or more below the sky part
  // in the background; otherwise the sky's exemption holds.
  bool lifts_land_part(const Candidate& c, const ContextCounts& counts) const {
    if (!(p_.sky_land_lift_share > 0) ||
        counts.pixels[kLand] < p_.sky_land_lift_share * c.pixel_count)
      return true;
    const cv::Mat1b land = c.mask & (context_(c.bbox) == kLand);
    const cv::Mat1f background = background_.background()(c.bbox);
    const cv::Mat1b sky = c.mask & (context_(c.bbox) == kSky);
    if (cv::mean(background, sky)[0] - cv::mean(background, land)[0] < kHazedLandMarginGrey)
      return true;
    return lifts_land(c.bbox, mean_lift_grey(slow_luma_, background_.background(), c.bbox, land));
  }

  // Whether the region's pixels change one way (lift_coherence_min), read against the ring's
  // change around_grey where that dimmed.
  bool changes_one_way(const Candidate& c, double around_grey) const {
    if (!(p_.lift_coherence_min > 0)) return true;
    const double offset_grey = around_grey <= -kDimmedRingGrey ? around_grey : 0.0;
    return change_coherence(slow_luma_, background_.background(), c.bbox, c.mask, offset_grey) >=
           p_.lift_coherence_min;
  }

  // Whether sway_band_share of the region's pixels or more lie in the sway band.
  bool in_sway_band(const Candidate& c) const {
    const ColumnRuns& band = parameter_maps().sway_band;
    if (!(p_.sway_band_share > 0) || band.empty()) return false;
    int inside = 0;
    for (int y = 0; y < c.mask.rows; ++y)
      for (int x = 0; x < c.mask.cols; ++x)
        inside += c.mask(y, x) && in_runs(band, {c.bbox.x + x, c.bbox.y + y});
    return inside >= p_.sway_band_share * c.pixel_count;
  }

  // Whether the ring around the region, whose change is around_grey, changed the way the region
  // did (lift_grey), by at least surround_lift_ratio_max of it; not where the ring dimmed and the
  // region darkened dimmed_lift_min_grey less than it.
  bool changes_with_surroundings(double lift_grey, double around_grey) const {
    if (p_.surround_lift_ratio_max <= 0) return false;
    if (p_.dimmed_lift_min_grey > 0 && around_grey <= -kDimmedRingGrey &&
        lift_grey - around_grey >= p_.dimmed_lift_min_grey)
      return false;
    return lift_grey * around_grey > 0 &&
           std::abs(around_grey) >= p_.surround_lift_ratio_max * std::abs(lift_grey);
  }

  // The tests that gate the raising of an alarm on a region that passes every clue and the
  // dynamics, the ring around it read once for them.
  bool may_raise(const Candidate& c, const Track& track, Context where, double lift_grey) const {
    const double around_grey = change_around_grey(c.bbox);
    return !changes_with_surroundings(lift_grey, around_grey) && !shifted_background(c) &&
           (where == kSky || track.raised_before || changes_one_way(c, around_grey)) &&
           !in_sway_band(c);
  }

  // The region's pixels by context.
  ContextCounts context_of(const Candidate& c) const {
    ContextCounts counts;
    for (int y = 0; y < c.mask.rows; ++y)
      for (int x = 0; x < c.mask.cols; ++x)
        if (c.mask(y, x)) ++counts.pixels[context_(c.bbox.y + y, c.bbox.x + x)];
    return counts;
  }

  // Whether some column's lowest region pixel is land or has land within gap_px below it.
  bool touches_land_below(const Candidate& c, int gap_px) const {
    return any_column_foot(c.mask, [&](int x, int y) {
      const int u = c.bbox.x + x, foot_v = c.bbox.y + y;
      for (int v = foot_v; v <= std::min(foot_v + gap_px, context_.rows - 1); ++v)
        if (context_(v, u) == kLand) return true;
      return false;
    });
  }

  // The texture clue over a region's blocks (WaveletBlocks), read where it has at least
  // min_blocks of them: undecided, and passed, on a flat background; else the frame's energy
  // below energy_ratio_max times the background's.
  bool texture_decreases(const Candidate& c, WaveletBlocks blocks, double min_blocks) const {
    const WaveletComparison e =
        compare_wavelet_energy(slow_luma_, background_.background(), c.bbox, c.mask, blocks);
    if (e.blocks < min_blocks) return false;
    const std::optional<double> ratio = e.ratio(p_.energy_floor_per_block);
    return !ratio || *ratio < p_.energy_ratio_max;
  }

  Verdict judge(const Candidate& c, const Track& track, const FrameInput& in) override {
    Verdict v;
    v.stages = stage::motion;
    const ContextCounts counts = context_of(c);
    const Context where = counts.majority();
    const bool colour = colour_fraction(c, in.bgr) >= p_.colour_fraction_min;
    const bool texture =
        texture_decreases(c, WaveletBlocks::touching, 0) ||
        (p_.energy_interior_blocks_min > 0 &&
         texture_decreases(c, WaveletBlocks::interior, p_.energy_interior_blocks_min));
    const bool dynamic = dynamics(track, where == kWater);
    // A.3 rejects water regions (glitter). Our choice: they pass when they stand on land, since
    // a shore fire's plume is seen against the lake behind it, while glitter lies on the water;
    // and a region off the land passes where its track keeps the land it stood on
    // (Track::kept_land_risk, as the FRI rule reads it, method_base.cpp; at any risk, min_fri 0:
    // the context asks where the smoke stands, the FRI rule what burns there).
    const double lift_grey = mean_lift_grey(slow_luma_, background_.background(), c.bbox, c.mask);
    const bool lifts = where == kSky ? lifts_land_part(c, counts) : lifts_land(c.bbox, lift_grey);
    const bool stands = where == kLand ||
                        (where == kSky && touches_land_below(c, int(p_.silhouette_gap_px))) ||
                        (where == kWater && touches_land_below(c, int(p_.water_foot_gap_px))) ||
                        (where != kLand && track.kept_land_risk(c.bbox, 0.0));
    const bool context_ok = lifts && stands;
    v.stages |= (colour ? stage::chroma : 0) | (texture ? stage::energy : 0) |
                (dynamic ? stage::dynamics : 0) | (context_ok ? stage::context : 0);
    v.score = colour + texture + dynamic + context_ok;
    // The dynamics verify a young plume's behaviour over time before the alarm; once it is
    // raised, the per-frame clues keep it (our choice, both variants): a plume that has shown
    // it grows and rises then spreads, its growth slows and the background learns its body, so
    // its segmented region stops growing in 3 of 4 steps and the alarm would be released while
    // the smoke is still there. Pooled over four seeds: cd +0.039 standard, +0.067 adaptive
    // (docs/EVALUATION_HISTORY.md).
    // On the far ground the height rule asks less (AdaptationParams::far_min_height_px), and a
    // raised alarm whose region no longer lifts the land goes at once (far_context_release).
    const AdaptationParams& far = adaptation_params();
    const bool on_far = on_far_ground(track);
    const double min_height_px = far.far_min_height_px > 0 && on_far
                                     ? std::min(far.far_min_height_px, p_.min_height_px)
                                     : p_.min_height_px;
    v.keep = colour && texture && context_ok && c.bbox.height >= min_height_px;
    v.keep_on_rules =
        p_.keep_without_lift > 0 && colour && texture && stands && c.bbox.height >= min_height_px;
    const bool sparse_on_water = where == kWater && track.history.back().fill() < p_.water_fill_min;
    v.pass = *v.keep && dynamic && !scattered(track) && !sparse_on_water &&
             may_raise(c, track, where, lift_grey);
    v.withdraw = (track.alarm_frames == 1 && stuck(track)) ||
                 (far.far_context_release > 0 && !context_ok && on_far);
    return v;
  }

  int confirm_frames() const override { return int(p_.confirm_frames); }
  // On the far ground an alarm is reported from the frame the motion adaptation says
  // (AdaptationParams::far_report_frame), elsewhere at once.
  int report_from_frame(const Track& track) const override {
    return on_far_ground(track) ? int(adaptation_params().far_report_frame) : 1;
  }

  Method3Params p_;
  CollinsBackground background_;
  ComponentScratch components_scratch_;
  cv::Mat1b context_, foreground_, slow_luma_;
  cv::Mat1w luma_mean_;  // in 1/256 grey (running_mean_q8)
  double segmented_t_s_ = -1e300;
};

}  // namespace

std::unique_ptr<Detector> make_method3(const DetectorConfig& config, const SceneMaps& maps) {
  return make_method<Method3, Method3Params>(config, maps);
}

std::vector<std::pair<std::string, double>> method3_parameters(
    const std::map<std::string, double>& overrides) {
  return parameters_of<Method3Params>(overrides);
}

}  // namespace vigil::detect
