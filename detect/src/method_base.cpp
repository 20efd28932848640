#include "method_base.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vigil/detect/placement.hpp"

namespace vigil::detect {
namespace {
// Our choice: an alarm is released after this many consecutive failing frames (10 s at 1 fps).
constexpr int kReleaseFrames = 10;
}  // namespace

MethodBase::MethodBase(const DetectorConfig& config, const SceneMaps& maps, bool blur_allowed,
                       int cell_px)
    : name_(std::string(to_string(config.method)) + "-" + to_string(config.variant)),
      adaptive_(config.variant == Variant::adaptive),
      blur_allowed_(blur_allowed),
      cell_px_(std::max(cell_px, 1)),
      config_(config),
      maps_(maps),
      stabiliser_(config.stabiliser) {
  if (!adaptive_) config_.adaptations = AdaptationSwitches::none();
  if (adaptive_ && maps.empty())
    throw std::invalid_argument(
        name_ +
        ": the adaptive variant needs the preset's maps (class, distance, coverage, fri); "
        "none were given. Build them with `vigil maps build` and `vigil risk build`, or "
        "run the standard variant");
  if (adaptive_ && config_.adaptations.fri && maps.fri.empty())
    throw std::invalid_argument(name_ +
                                ": the FRI adaptation needs the preset's fire risk layer; run "
                                "`vigil risk build`, or switch the fri adaptation off");
  if (!maps.empty()) start(maps.pixel_class.size());
}

void MethodBase::start(cv::Size frame_size) {
  validate_maps(maps_, frame_size);
  frame_size_ = frame_size;
  // §5: the per-pixel parameters are computed once per preset, never per frame.
  parameter_maps_ = build_parameter_maps(maps_, frame_size, config_.adaptations,
                                         config_.adaptation_params, blur_allowed_, cell_px_);
}

std::vector<Candidate> MethodBase::candidates_from(const cv::Mat1b& foreground, int min_pixels,
                                                   int merge_gap_px,
                                                   ComponentScratch& scratch) const {
  if (!adaptive_ || !config_.adaptations.min_area)
    return candidates_of(foreground, min_pixels, merge_gap_px, scratch);
  return candidates_by_area(foreground, maps_, parameter_maps_.map_edges, min_pixels,
                            int(config_.adaptation_params.candidate_floor_px), merge_gap_px,
                            scratch);
}

FrameResult MethodBase::process(const cv::Mat& bgr, double t_s) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument(name_ + ": frames must be 8-bit, 3-channel BGR");
  if (frame_size_.empty()) start(bgr.size());
  if (bgr.size() != frame_size_)
    throw std::invalid_argument(name_ + ": frame of " + std::to_string(bgr.cols) + "x" +
                                std::to_string(bgr.rows) + ", expected " +
                                std::to_string(frame_size_.width) + "x" +
                                std::to_string(frame_size_.height));
  if (frames_ > 0 && !(t_s > last_t_s_))
    throw std::invalid_argument(name_ + ": frame times must increase");
  const double dt_s = frames_ > 0 ? t_s - last_t_s_ : 0.0;
  if (frames_ > 0) {
    // A running estimate of the frame rate (flicker needs >= 8 fps).
    const double rate = 1.0 / dt_s;
    fps_ = frames_ == 1 ? rate : 0.8 * fps_ + 0.2 * rate;
  }
  ++frames_;
  last_t_s_ = t_s;

  // Our choice, both variants: the frame is shifted back onto the preset's first view before
  // anything else, so that mast shake does not move edges across the per-pixel models.
  const std::optional<cv::Point2d> compensated = stabiliser_.apply(bgr, t_s, stabilised_);
  const cv::Mat& frame = compensated ? stabilised_ : bgr;
  if (needs_chroma())
    luma_and_chroma(frame, luma_, chroma_, scratch_);
  else if (needs_luma())
    cv::cvtColor(frame, luma_, cv::COLOR_BGR2GRAY);  // the same weights as Y of YCrCb
  if (needs_luma()) {
    // Our choice, both variants: a 3x3 Gaussian first. Sensor and JPEG noise fall ~2.5x, so the
    // adaptive thresholds settle lower and faint distant smoke (wider than 3 px) passes them.
    cv::GaussianBlur(luma_, smoothed_, cv::Size(3, 3), 0);
    std::swap(luma_, smoothed_);
  }
  if (needs_luma() && parameter_maps_.blur_active) {
    // §5: near terrain blurred horizontally, so swaying vegetation averages out.
    variable_horizontal_box(luma_, parameter_maps_.blur_radius_px, blurred_);
    std::swap(luma_, blurred_);
  }
  const FrameInput in{frame, luma_, chroma_, t_s, dt_s, fps_};
  std::vector<Candidate> candidates = find_candidates(in);
  std::vector<cv::Rect> boxes;
  for (const auto& c : candidates)
    boxes.push_back(c.bbox);
  const std::vector<Track*> tracks = tracker_.associate(boxes);

  const auto& on = config_.adaptations;
  const auto& params = config_.adaptation_params;
  FrameResult out;
  out.compensated_shift_px = compensated.value_or(cv::Point2d());
  // Every region is measured before any is judged: a piece of a plume seen against the sky
  // takes its measure from the piece below it (measure_sky_pieces).
  out.regions.resize(candidates.size());
  std::vector<bool> is_measured(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    Region& r = out.regions[i];
    r.track_id = tracks[i]->id;
    r.bbox = candidates[i].bbox;
    r.pixel_count = candidates[i].pixel_count;
    r.mask = std::move(candidates[i].mask);
    is_measured[i] =
        measure_region(maps_, r, parameter_maps_.crest_near_side, params.water_foot_lift_max_m);
  }
  std::vector<std::optional<std::size_t>> lender(candidates.size());
  if (params.sky_piece_measure > 0) lender = measure_sky_pieces(out.regions, is_measured);
  measure_on_skyline(maps_, out.regions, is_measured, int(params.skyline_foot_gap_px));
  const std::vector<double> plume_area_m2 =
      params.plume_piece_area > 0 ? plume_areas_m2(out.regions, lender) : std::vector<double>{};
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    Region& r = out.regions[i];
    Track& track = *tracks[i];
    const bool measured = is_measured[i];
    if (r.ground_px && (!track.lowest_ground_px || r.ground_px->y > track.lowest_ground_px->y))
      track.lowest_ground_px = r.ground_px;
    // Pooled over seeds 1-4, when the foot and the source were added: Method 3 adaptive cd
    // +0.018, Method 1 +0.003, no added false alarm (docs/EVALUATION.md).
    const double growth_coverage_m2 =
        measured ? growth_coverage(maps_, r, track.lowest_ground_px) : INFINITY;
    double centroid_y = 0;
    for (int y = 0; y < r.mask.rows; ++y)
      centroid_y += double(cv::countNonZero(r.mask.row(y))) * (r.bbox.y + y);
    // This frame's observation is recorded before the method judges it, so that its tests over
    // time read the region as it is now (our choice; until the sixteenth pass they read the
    // last frame's as the newest, which delayed every alarm by a frame). The rules below compare
    // with observations at least growth_window_s > 0 old, never this one.
    track.record(
        {t_s, r.pixel_count, growth_coverage_m2, centroid_y / std::max(r.pixel_count, 1), r.bbox});
    const Candidate view{r.bbox, r.mask, r.pixel_count};
    const Verdict verdict = judge(view, track, in);
    r.stages_passed = verdict.stages;
    r.score = verdict.score;
    bool rules = true;
    // §5 rules. A region with no ground pixel (all sky) has no area and no risk: it fails them,
    // unless it took the measure of the piece of plume below it (measure_sky_pieces).
    if (on.min_area) {
      // The track's largest area so far (AdaptationParams::min_area_of_track): smoke does not
      // shrink while it is being confirmed, its segmented region does. A base and the sky
      // pieces that took its measure count as one plume (AdaptationParams::plume_piece_area).
      const double area_m2 = plume_area_m2.empty() ? r.area_min_m2 : plume_area_m2[i];
      if (measured) track.largest_area_m2 = std::max(track.largest_area_m2, area_m2);
      const double largest_m2 = params.min_area_of_track > 0 ? track.largest_area_m2 : 0.0;
      const bool ok = measured && passes_min_area(r, std::max(largest_m2, area_m2));
      r.stages_passed |= ok ? stage::min_area : 0;
      rules &= ok;
    }
    if (on.growth) {
      const Observation* before = track.before(t_s, params.growth_window_s);
      const AreaPair areas = before
                                 ? comparable_areas(r.pixel_count, growth_coverage_m2,
                                                    before->pixel_count, before->growth_coverage_m2)
                                 : AreaPair{};
      const bool ok =
          measured && (!before || passes_growth(areas.now_m2, areas.before_m2, t_s - before->t_s));
      r.stages_passed |= ok ? stage::growth : 0;
      rules &= ok;
    }
    bool on_water_without_risk = false;
    if (on.fri) {
      const bool ok = measured && passes_fri(r, params);
      r.stages_passed |= ok ? stage::fri : 0;
      if (ok && r.foot_on_land) track.stood_on_land(r.foot_fri);
      // A region off the land keeps the risk of the land its track stood on (our choice,
      // Track::kept_land_risk). A raised alarm's region where it last stood on land
      // (Track::kept_foot): the plume's base fades into the background, and its region's foot
      // lifts off the ground it rises from. Seeds 1-4, when added: Method 3 adaptive cd 0.795 ->
      // 0.802 (seed 2's smoke04 37 -> 89 frames), no added false alarm. And, alarmed or not, any
      // region of a track that has stood on burnable land for kSettledLandFrames: the wind
      // carries a shore fire's visible smoke over the lake behind it. Seeds 1-4, when added:
      // Method 1 adaptive 36 -> 37 sequences (seed 1's smoke10), no other figure moved.
      const std::optional<double> kept_risk =
          ok || !measured ? std::nullopt : track.kept_land_risk(r.bbox, params.fri_min);
      const bool keeps_land = kept_risk.has_value();
      if (keeps_land) {
        r.foot_fri = *kept_risk;
        r.stages_passed |= stage::fri;
      }
      rules &= ok || keeps_land;
      on_water_without_risk =
          !ok && !keeps_land && measured && r.water_pixel_count == r.pixel_count;
    }
    // The §5 rules, like a method's tests over time (Verdict::keep), verify an alarm before it
    // is raised; once raised, the method's per-frame clues keep it, but for the two releases
    // below. Our choice: the rules measure the segmented foreground, which shrinks as the
    // background learns a lasting plume's body (its base and edges stay), while the smoke
    // itself does not shrink below 30 m^2 or stop being over burnable ground. Pooled over four
    // suite seeds, when added: cd +0.004 (m1), +0.005 (m3), no added false alarm
    // (docs/EVALUATION_HISTORY.md). Where the variant's rules still hold, a method may keep the
    // alarm on weaker clues (Verdict::keep_on_rules): the maps vouch for the region.
    const bool applies_rules = on.min_area || on.growth || on.fri;
    bool passed = track.alarmed ? verdict.keep.value_or(verdict.pass) ||
                                      (applies_rules && rules && verdict.keep_on_rules)
                                : verdict.pass && rules;
    // The growth rule's lower side (AdaptationParams::smoke_speed_min_m_s): a region that has
    // held still for longer than smoke can is a patch of lasting change; the alarm goes, and is
    // not raised again while the region holds. Until the forty-first pass the rule read raised
    // alarms alone, and the next frames raised it again: Method 2, which confirms in one frame,
    // kept a still patch's alarm every other frame.
    const bool held_still =
        on.growth && measured &&
        track.still_run().span_s >= longest_still_s(r.distance_median_m, maps_.focal_length_px,
                                                    cell_px_, still_outline_cells(), params);
    if (held_still) passed = false;
    // The FRI rule on a raised alarm whose region lies wholly on risk-free water (our choice):
    // smoke seen against a lake is either rising from the shore, and then its region reaches the
    // land, or drifted there from a fire whose own region carries the alarm; what stays is
    // glitter that raised the alarm while its foot touched the shore. Seeds 1-4, when added:
    // Method 3 adaptive fa 57 -> 47 frames, no smoke frame lost (docs/EVALUATION_HISTORY.md).
    // And the method's own withdrawal, in both variants (Verdict::withdraw).
    const bool was_alarmed = track.alarmed;
    if (track.alarmed && (held_still || on_water_without_risk || verdict.withdraw)) {
      passed = false;
      track.alarmed = false;
    }
    // Before the alarm, a frame that holds (Verdict::hold) where the rules do keeps the count;
    // not a region held still past its time, nor an alarm just released.
    const bool holds = !was_alarmed && !passed && !held_still && rules && verdict.hold;
    track.passes = passed ? track.passes + 1 : holds ? track.passes : 0;
    track.fails = passed ? 0 : track.fails + 1;
    if (track.fails >= kReleaseFrames) track.alarmed = false;
    if (track.passes >= confirm_frames()) {
      r.stages_passed |= stage::confirmed;
      track.alarmed = true;
    }
    track.alarm_frames = track.alarmed ? track.alarm_frames + 1 : 0;
    track.raised_before |= track.alarmed;
    if (!track.alarmed)
      track.kept_foot.reset();
    else
      track.keep_foot(r.bbox, r.foot_on_land, r.foot_fri);
    // A raised alarm stays while the track is seen and has not failed kReleaseFrames times in a
    // row, in both variants alike: clues flicker frame to frame on a plume that is still there.
    r.alarm = track.alarmed && track.alarm_frames >= report_from_frame(track);
  }
  std::vector<std::optional<cv::Point>> track_lowest;
  for (const Track* track : tracks)
    track_lowest.push_back(track->lowest_ground_px);
  place_ground_points(maps_, out.regions, track_lowest);
  return out;
}

}  // namespace vigil::detect
