#pragma once
// The per-pixel parameter maps of the adaptive variants (§5), computed once when a preset's maps
// are loaded, and the region rules shared by every method: minimum area, growth rate, FRI.

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

#include "vigil/detect/detector.hpp"
#include "vigil/detect/image_ops.hpp"
#include "vigil/detect/params.hpp"

namespace vigil::detect {

// Throws std::invalid_argument when the maps do not fit the frame size or hold values no ray
// cast can give: NaN or non-positive coverage / distance on a pixel with a ground point (terrain,
// water), negative coverage anywhere, FRI outside [0, 1], an unknown class.
void validate_maps(const SceneMaps& maps, cv::Size frame_size);

struct ParameterMaps {
  // Multiplies the motion threshold: 1 + 0.10 g(x), g = +1 at the nearest ground, -1 at the
  // farthest and in the sky (ALGORITHMS.md A.5.1). Empty (= one everywhere) when the adaptation
  // is off.
  cv::Mat1f threshold_scale;
  // Radius r of the horizontal box blur (length 2r + 1) per pixel, 0 = none (A.5.2); empty when
  // the adaptation is off.
  cv::Mat1b blur_radius_px;
  bool blur_active = false;
  // 255 within AdaptationParams::edge_radius_px of an edge of the maps (a change of class, or a
  // jump of ground distance): where the threshold is not lowered, and where a candidate below the
  // method's pixel minimum is not kept by its area. Empty when neither adaptation is on.
  cv::Mat1b map_edges;
  // Where the ground lies AdaptationParams::far_thin_box_from_m away or more: where the
  // thin-change test's box is AdaptationParams::far_thin_box_px wide. Empty when the motion
  // adaptation is off.
  ColumnRuns far_ground;
  // The background's time constant per pixel in multiples of the method's, where it is not 1:
  // D / AdaptationParams::slow_background_from_m on ground (land or water) D away, within 1 to
  // AdaptationParams::slow_background_max, in steps of kTimeScaleStep; 1 in the sky. Empty
  // when the motion adaptation is off or the cap is 1.
  ValueRuns background_time_scale;
  // The near ground just below a crest: ground pixels with ground more than
  // AdaptationParams::edge_distance_ratio times as far within crest_reach_px above them in their
  // column, where crest_reach_px is AdaptationParams::edge_radius_px plus the method's cell
  // (Method 2's bin) less one. A region whose near pixels all lie there is smoke seen above the
  // crest, behind it: its conservative area is read at the ground behind (measure_region). Empty
  // when the min-area adaptation is off.
  ColumnRuns crest_near_side;
  // Where near vegetation's sway reaches across a skyline or a crest in front of far ground: in
  // each column, where a pixel the blur leaves as it is (sky, or ground more than
  // AdaptationParams::edge_distance_ratio times as far) lies above one it blurs by r (near
  // ground), the rows within r of that edge, on either side: the sway spans L = 2r + 1 px
  // (AdaptationParams::blur_sway_amplitude_m), r either way, and where the crest slopes its
  // silhouette moves up and down by as much over the far pixels, which are not blurred. Empty
  // when the blur is off.
  ColumnRuns sway_band;
};

// The step of ParameterMaps::background_time_scale: 0.05 of the base's time constant, 1 frame
// at Method 3's 20, finer than any choice the grid of docs/EVALUATION.md tells apart.
inline constexpr double kTimeScaleStep = 0.05;

// cell_px: the side of the cells a method's regions are made of (1 px; Method 2's bins).
ParameterMaps build_parameter_maps(const SceneMaps& maps, cv::Size frame_size,
                                   const AdaptationSwitches& switches,
                                   const AdaptationParams& params, bool blur_allowed,
                                   int cell_px = 1);

// out(x) = mean of in over [x - r(x), x + r(x)] on the same row (clamped at the borders): one
// pass of a row prefix sum, so the cost does not depend on the lengths.
void variable_horizontal_box(const cv::Mat1b& in, const cv::Mat1b& radius_px, cv::Mat1b& out);

// Fills the map-derived fields of a region (areas, distances, ground point, mean and foot FRI,
// foot coverage) from the pixels of its mask; fields stay 0 / empty without maps. Returns false
// when the region has no pixel with a ground point (all sky): its area and risk are unknown.
// With crest_near_side (ParameterMaps), the conservative area is read at the smallest coverage
// among the region's ground pixels off it, when it has any. With water_foot_lift_max_m > 0, a
// region mostly on water whose foot is off the land takes the highest risk of the land below
// its columns' lowest pixels, through the water, within half its height and that many metres
// at the land's distance (AdaptationParams::water_foot_lift_max_m); foot_on_land stays false.
bool measure_region(const SceneMaps& maps, Region& region, const ColumnRuns& crest_near_side = {},
                    double water_foot_lift_max_m = 0);

// The smallest coverage among the ground pixels of a mask at bbox, m^2; infinite when none of
// its pixels sees ground (all sky).
double min_ground_coverage_m2(const SceneMaps& maps, const cv::Rect& bbox, const cv::Mat1b& mask);

// The candidates of a foreground under the min-area rule (§5: the pixel minimum gives way to
// one in m^2): components of at least min_pixels pixels (candidates_of), and smaller ones down
// to floor_px whose conservative area, smallest ground coverage times pixel count, reaches
// 30 m^2 (AdaptationParams::candidate_floor_px) and none of whose pixels lies on the edges of
// the maps (ParameterMaps::map_edges; empty: none).
std::vector<Candidate> candidates_by_area(const cv::Mat1b& foreground, const SceneMaps& maps,
                                          const cv::Mat1b& edges, int min_pixels, int floor_px,
                                          int merge_gap_px, ComponentScratch& scratch);

// The coverage the growth rule reads a region's area at, m^2: the smallest of its own pixels',
// of the ground at its foot (Region::foot_coverage_m2) and of its track's source, the lowest
// ground point the track has had (Track::lowest_ground_px; empty = none). Our choice, the
// paper's conservative min-coverage formula carried to where the smoke may stand: in front of
// the land its pixels show, as near as the ground it rises from. A plume rising from a crest, or
// one whose base has faded into the background, shows only the land far behind it, whose
// coverage (50 m^2 against 0.7 at 1.2 km, seed 4) would read as a burst.
double growth_coverage(const SceneMaps& maps, const Region& region,
                       std::optional<cv::Point> source_px);

// The areas the growth rule compares: both observations' pixel counts times the smaller of their
// coverages (growth_coverage): smoke stays at its source's distance, but a frame whose
// segmentation misses the plume's base sees only the farther terrain behind the plume, whose
// coverage (up to 20x larger at 1 km against land 6 km away) would read as a burst of growth.
struct AreaPair {
  double now_m2 = 0, before_m2 = 0;
};
AreaPair comparable_areas(int pixels_now, double coverage_now_m2, int pixels_before,
                          double coverage_before_m2);

// §5 rules. The growth rule needs the area a while ago (none: passes). The FRI rule judges the
// region's foot_fri (our choice, see docs/DETECTORS.md): the paper's mean over the whole region
// rejects a shore fire whose plume is seen against the lake behind it.
// passes_min_area: the region's conservative area, or the largest its track has measured
// (largest_area_m2; 0 = none), reaches 30 m^2.
bool passes_min_area(const Region& region, double largest_area_m2 = 0);
bool passes_growth(double area_now_m2, double area_before_m2, double dt_s);
bool passes_fri(const Region& region, const AdaptationParams& params);
// How long smoke at distance_m can keep its region's outline unchanged, s: the time it takes,
// at AdaptationParams::smoke_speed_min_m_s, to move it by outline_cells cells of cell_px
// (AdaptationParams::still_outline_cells, or the method's own); infinite without a focal length
// or a distance, and at 0 cells (no release).
double longest_still_s(double distance_m, double focal_length_px, double cell_px,
                       double outline_cells, const AdaptationParams& params);

}  // namespace vigil::detect
