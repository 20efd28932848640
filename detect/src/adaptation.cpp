#include "vigil/detect/adaptation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "vigil/detect/image_ops.hpp"
#include "vigil/detect/placement.hpp"

namespace vigil::detect {
namespace {

std::string at(int u, int v) {
  return " at pixel (" + std::to_string(u) + "," + std::to_string(v) + ")";
}

void check_size(const cv::Mat& m, cv::Size frame_size, const char* name) {
  if (!m.empty() && m.size() != frame_size)
    throw std::invalid_argument(std::string("maps: the ") + name + " layer is " +
                                std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                                ", the frames " + std::to_string(frame_size.width) + "x" +
                                std::to_string(frame_size.height));
}

// How far below a region's foot its source may lie unseen, px: the segmentation of a faint
// plume seldom reaches the ground it rises from (our choice; Method 3's silhouette gap is 3).
constexpr int kFootGapPx = 2;

// The ground at the region's foot: each column's lowest region pixel and the kFootGapPx pixels
// below it. Our choice: a plume stands in front of the terrain its upper pixels show (a shore
// fire's smoke drifts over the lake behind it, a ridge fire's over the next valley), so what
// the ground that burns is like is read where the smoke rises. Fills the region's foot_fri (the
// highest risk there), foot_coverage_m2 (the smallest coverage) and foot_on_land. With
// water_foot_lift_max_m > 0 (a region mostly on water: AdaptationParams::water_foot_lift_max_m),
// a foot off the land takes the risk of the land below it.
void measure_foot(const SceneMaps& maps, Region& region, double water_foot_lift_max_m) {
  double highest_fri = 0, smallest_coverage_m2 = INFINITY;
  any_column_foot(region.mask, [&](int x, int y) {
    const int u = region.bbox.x + x;
    const int foot_v = region.bbox.y + y;
    for (int v = foot_v; v <= std::min(foot_v + kFootGapPx, maps.pixel_class.rows - 1); ++v) {
      const std::uint8_t c = maps.pixel_class(v, u);
      if (!has_ground(c)) continue;
      region.foot_on_land |= c == pixel_class::terrain;
      if (!maps.fri.empty()) highest_fri = std::max(highest_fri, double(maps.fri(v, u)));
      smallest_coverage_m2 = std::min(smallest_coverage_m2, double(maps.coverage_m2(v, u)));
    }
    return false;  // every column
  });
  region.foot_fri = highest_fri;
  region.foot_coverage_m2 = smallest_coverage_m2;
  if (region.foot_on_land || !(water_foot_lift_max_m > 0) || !(maps.focal_length_px > 0) ||
      maps.fri.empty())
    return;
  // A region lifted above the land by more than half its height does not stand on it.
  const int reach_px = std::min(kPlumePieceGapPx, region.bbox.height / 2);
  any_column_foot(region.mask, [&](int x, int y) {
    const cv::Point foot(region.bbox.x + x, region.bbox.y + y);
    const auto land = land_below_water(maps, foot, reach_px);
    if (land &&
        (land->y - foot.y) * double(maps.distance_m(land->y, land->x)) / maps.focal_length_px <=
            water_foot_lift_max_m)
      region.foot_fri = std::max(region.foot_fri, double(maps.fri(land->y, land->x)));
    return false;  // every column
  });
}

// log(D) per pixel, sky (no ground point) at d_max_m: what A.5.1's g and the edges are read from.
cv::Mat1f log_distance_plane(const SceneMaps& maps, cv::Size frame_size, double d_max_m) {
  cv::Mat1f log_distance(frame_size);
  for (int v = 0; v < frame_size.height; ++v)
    for (int u = 0; u < frame_size.width; ++u) {
      const double d = has_ground(maps.pixel_class(v, u)) ? double(maps.distance_m(v, u)) : d_max_m;
      log_distance(v, u) = float(std::log(std::max(d, 1.0)));
    }
  return log_distance;
}

// The pixels within radius_px of an edge of the maps: a change of class (sky, ground, water) or
// a jump of ground distance by more than distance_ratio.
cv::Mat1b map_edges(const SceneMaps& maps, const cv::Mat1f& log_distance, double radius_px,
                    double distance_ratio) {
  const cv::Size frame_size = log_distance.size();
  cv::Mat1b edges(frame_size, std::uint8_t(0));
  const int radius = int(std::round(radius_px));
  if (radius <= 0) return edges;
  cv::Mat1b surface(frame_size);
  for (int v = 0; v < frame_size.height; ++v)
    for (int u = 0; u < frame_size.width; ++u) {
      const std::uint8_t c = maps.pixel_class(v, u);
      surface(v, u) = c == pixel_class::water ? 2 : has_ground(c) ? 0 : 1;
    }
  // Max minus min over the window, by a dilation and an erosion.
  const cv::Mat window =
      cv::getStructuringElement(cv::MORPH_RECT, {2 * radius + 1, 2 * radius + 1});
  cv::Mat1b surface_max, surface_min;
  cv::Mat1f log_max, log_min;
  cv::dilate(surface, surface_max, window);
  cv::erode(surface, surface_min, window);
  cv::dilate(log_distance, log_max, window);
  cv::erode(log_distance, log_min, window);
  const float log_ratio = float(std::log(std::max(distance_ratio, 1.0)));
  for (int v = 0; v < frame_size.height; ++v)
    for (int u = 0; u < frame_size.width; ++u)
      edges(v, u) =
          surface_max(v, u) != surface_min(v, u) || log_max(v, u) - log_min(v, u) > log_ratio;
  return edges;
}

// ParameterMaps::crest_near_side: per column, a ground pixel whose ground reach_px rows above or
// fewer lies more than distance_ratio times as far.
ColumnRuns crest_near_side(const SceneMaps& maps, cv::Size frame_size, int reach_px,
                           double distance_ratio) {
  cv::Mat1b near_side(frame_size, std::uint8_t(0));
  for (int u = 0; u < frame_size.width; ++u)
    for (int v = 1; v < frame_size.height; ++v) {
      if (!has_ground(maps.pixel_class(v, u))) continue;
      const double limit_m = distance_ratio * maps.distance_m(v, u);
      for (int k = 1; k <= reach_px && v - k >= 0; ++k)
        if (has_ground(maps.pixel_class(v - k, u)) && maps.distance_m(v - k, u) > limit_m) {
          near_side(v, u) = 255;
          break;
        }
    }
  return column_runs(near_side);
}

// ParameterMaps::sway_band from the blur's radii: at the edges where the pixel above a blurred
// one is sky or ground more than distance_ratio times as far (a skyline or a crest, not the
// distance along a slope at which the blur starts).
ColumnRuns sway_band(const SceneMaps& maps, const cv::Mat1b& blur_radius_px,
                     double distance_ratio) {
  cv::Mat1b band(blur_radius_px.size(), std::uint8_t(0));
  for (int v = 1; v < band.rows; ++v)
    for (int u = 0; u < band.cols; ++u) {
      const int r = blur_radius_px(v, u);
      if (r == 0 || blur_radius_px(v - 1, u) != 0) continue;
      if (has_ground(maps.pixel_class(v - 1, u)) &&
          !(maps.distance_m(v - 1, u) > distance_ratio * maps.distance_m(v, u)))
        continue;
      // The sway's reach: r px either way (a span of L = 2r + 1).
      band(cv::Range(std::max(v - r, 0), std::min(v + r + 1, band.rows)), cv::Range(u, u + 1))
          .setTo(255);
    }
  return column_runs(band);
}

}  // namespace

void validate_maps(const SceneMaps& maps, cv::Size frame_size) {
  if (maps.empty()) return;
  check_size(maps.pixel_class, frame_size, "class");
  check_size(maps.distance_m, frame_size, "distance");
  check_size(maps.coverage_m2, frame_size, "coverage");
  check_size(maps.fri, frame_size, "fri");
  if (!(maps.focal_length_px >= 0 && std::isfinite(maps.focal_length_px)))
    throw std::invalid_argument("maps: the focal length must be 0 (unknown) or positive, px, not " +
                                std::to_string(maps.focal_length_px));
  if (maps.distance_m.empty() || maps.coverage_m2.empty())
    throw std::invalid_argument("maps: the class layer comes without distance or coverage");
  for (int v = 0; v < frame_size.height; ++v)
    for (int u = 0; u < frame_size.width; ++u) {
      const std::uint8_t c = maps.pixel_class(v, u);
      if (c > pixel_class::water)
        throw std::invalid_argument("maps: unknown pixel class" + at(u, v));
      const float d = maps.distance_m(v, u), a = maps.coverage_m2(v, u);
      if (a < 0) throw std::invalid_argument("maps: negative coverage" + at(u, v));
      if (has_ground(c) && !(std::isfinite(a) && a > 0))
        throw std::invalid_argument("maps: NaN or zero coverage on a ground pixel" + at(u, v));
      if (has_ground(c) && !(std::isfinite(d) && d > 0))
        throw std::invalid_argument("maps: NaN or non-positive distance on a ground pixel" +
                                    at(u, v));
      if (!maps.fri.empty()) {
        const float f = maps.fri(v, u);
        if (f < 0 || f > 1 || (has_ground(c) && std::isnan(f)))
          throw std::invalid_argument("maps: fire risk index outside [0, 1]" + at(u, v));
      }
    }
}

ParameterMaps build_parameter_maps(const SceneMaps& maps, cv::Size frame_size,
                                   const AdaptationSwitches& switches,
                                   const AdaptationParams& params, bool blur_allowed, int cell_px) {
  ParameterMaps out;
  // Only the maps an adaptation uses are allocated (a 1080p float map is 8 MB).
  const bool blur = switches.blur && blur_allowed;
  // The min-area rule reads the edges of the maps too (candidates_by_area).
  const bool edges_needed = switches.motion_threshold || switches.min_area;
  if (maps.empty() || !(edges_needed || blur)) return out;
  cv::Mat1b far_ground;
  cv::Mat1f time_scale;  // only while the maps are built: kept as runs
  if (switches.motion_threshold) {
    out.threshold_scale = cv::Mat1f(frame_size, 1.0f);
    far_ground = cv::Mat1b(frame_size, std::uint8_t(0));
    if (params.slow_background_max > 1) time_scale = cv::Mat1f(frame_size, 1.0f);
  }
  if (blur) out.blur_radius_px = cv::Mat1b(frame_size, std::uint8_t(0));
  std::vector<float> ground;
  for (int v = 0; v < frame_size.height; ++v)
    for (int u = 0; u < frame_size.width; ++u)
      if (has_ground(maps.pixel_class(v, u))) ground.push_back(maps.distance_m(v, u));
  if (ground.empty()) return out;
  std::sort(ground.begin(), ground.end());
  const double d_min = ground.front(), d_max = ground.back();
  const double blur_max = std::clamp(params.blur_max_px, 1.0, 255.0);
  // The distance at which the blur is blur_max long: where a sway of the given amplitude spans
  // blur_max pixels (L = A f / D), or without a focal length A.5's quantile of the ground.
  const double d_ref =
      maps.focal_length_px > 0
          ? params.blur_sway_amplitude_m * maps.focal_length_px / blur_max
          : ground[std::size_t(params.blur_reference_quantile * (ground.size() - 1))];
  // Our choice: g runs linearly in log distance. A preset's ground spans three decades (100 m to
  // tens of km); linear in metres would make everything nearer than half the horizon distance
  // less sensitive, the 1-14 km where smoke is watched for included (ALGORITHMS.md A.5.1 names
  // the log mapping as the alternative).
  const double log_min = std::log(std::max(d_min, 1.0));
  const double log_span = std::max(std::log(std::max(d_max, 1.0)) - log_min, 1e-6);
  const cv::Mat1f log_distance =
      edges_needed ? log_distance_plane(maps, frame_size, d_max) : cv::Mat1f();
  if (edges_needed)
    out.map_edges =
        map_edges(maps, log_distance, params.edge_radius_px, params.edge_distance_ratio);
  const cv::Mat1b& edges = out.map_edges;
  for (int v = 0; v < frame_size.height; ++v)
    for (int u = 0; u < frame_size.width; ++u) {
      const std::uint8_t c = maps.pixel_class(v, u);
      const double d = has_ground(c) ? double(maps.distance_m(v, u)) : d_max;
      if (switches.motion_threshold) {
        // A.5.1: g = +1 at the nearest ground (threshold +10 %, less sensitive), -1 at the
        // farthest and in the sky (-10 %, distant movement is small); near an edge of the maps
        // not below 0 (AdaptationParams::edge_radius_px).
        double g = std::clamp(1.0 - 2.0 * (log_distance(v, u) - log_min) / log_span, -1.0, 1.0);
        if (edges(v, u)) g = std::max(g, 0.0);
        out.threshold_scale(v, u) = float(1.0 + paper::kThresholdScaleMax * g);
        if (has_ground(c) && d >= params.far_thin_box_from_m) far_ground(v, u) = 255;
        // The background's time constant in proportion to the ground's distance
        // (AdaptationParams::slow_background_from_m).
        if (!time_scale.empty() && has_ground(c)) {
          const double scale = std::clamp(d / std::max(params.slow_background_from_m, 1.0), 1.0,
                                          params.slow_background_max);
          time_scale(v, u) = float(std::round(scale / kTimeScaleStep) * kTimeScaleStep);
        }
      }
      if (blur && has_ground(c)) {
        // A.5.2: length L = clamp(round(L_max D_ref / D), 1, L_max); radius (L - 1) / 2.
        const double length = std::clamp(std::round(blur_max * d_ref / d), 1.0, blur_max);
        out.blur_radius_px(v, u) = std::uint8_t((int(length) - 1) / 2);
      }
    }
  out.blur_active = blur && cv::countNonZero(out.blur_radius_px) > 0;
  if (out.blur_active)
    out.sway_band = sway_band(maps, out.blur_radius_px, params.edge_distance_ratio);
  if (switches.motion_threshold) out.far_ground = column_runs(far_ground);
  if (!time_scale.empty()) out.background_time_scale = value_runs(time_scale, 1.0f);
  if (switches.min_area)
    out.crest_near_side =
        crest_near_side(maps, frame_size, int(std::round(params.edge_radius_px)) + cell_px - 1,
                        params.edge_distance_ratio);
  return out;
}

void variable_horizontal_box(const cv::Mat1b& in, const cv::Mat1b& radius_px, cv::Mat1b& out) {
  CV_Assert(in.size() == radius_px.size());
  out.create(in.size());
  std::vector<std::uint32_t> prefix(std::size_t(in.cols) + 1);
  for (int v = 0; v < in.rows; ++v) {
    const std::uint8_t* src = in.ptr(v);
    const std::uint8_t* rad = radius_px.ptr(v);
    std::uint8_t* dst = out.ptr(v);
    if (cv::countNonZero(radius_px.row(v)) == 0) {  // far rows: nothing to blur
      std::copy(src, src + in.cols, dst);
      continue;
    }
    prefix[0] = 0;
    for (int u = 0; u < in.cols; ++u)
      prefix[std::size_t(u) + 1] = prefix[std::size_t(u)] + src[u];
    for (int u = 0; u < in.cols; ++u) {
      const int r = rad[u];
      if (r == 0) {
        dst[u] = src[u];
        continue;
      }
      const int lo = std::max(u - r, 0), hi = std::min(u + r, in.cols - 1);
      const std::uint32_t sum = prefix[std::size_t(hi) + 1] - prefix[std::size_t(lo)];
      const std::uint32_t n = std::uint32_t(hi - lo + 1);
      dst[u] = std::uint8_t((sum + n / 2) / n);
    }
  }
}

double min_ground_coverage_m2(const SceneMaps& maps, const cv::Rect& bbox, const cv::Mat1b& mask) {
  double min_cov = INFINITY;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const int u = bbox.x + x, v = bbox.y + y;
      if (mask(y, x) && has_ground(maps.pixel_class(v, u)))
        min_cov = std::min(min_cov, double(maps.coverage_m2(v, u)));
    }
  return min_cov;
}

std::vector<Candidate> candidates_by_area(const cv::Mat1b& foreground, const SceneMaps& maps,
                                          const cv::Mat1b& edges, int min_pixels, int floor_px,
                                          int merge_gap_px, ComponentScratch& scratch) {
  floor_px = std::max(floor_px, 1);
  if (floor_px >= min_pixels) return candidates_of(foreground, min_pixels, merge_gap_px, scratch);
  std::vector<Candidate> candidates = candidates_of(foreground, floor_px, merge_gap_px, scratch);
  std::erase_if(candidates, [&](const Candidate& c) {
    if (c.pixel_count >= min_pixels) return false;
    // A few pixels on an edge of the maps mix two surfaces that brighten apart (the reason the
    // threshold is not lowered there, AdaptationParams::edge_radius_px): a skyline's shimmer,
    // not a plume's core.
    if (!edges.empty() && cv::countNonZero(edges(c.bbox) & c.mask) > 0) return true;
    // All sky (no ground pixel): its area is unknown, as in measure_region.
    const double coverage_m2 = min_ground_coverage_m2(maps, c.bbox, c.mask);
    return !(std::isfinite(coverage_m2) && coverage_m2 * c.pixel_count >= paper::kMinRegionArea_m2);
  });
  return candidates;
}

bool measure_region(const SceneMaps& maps, Region& region, const ColumnRuns& crest_near_side,
                    double water_foot_lift_max_m) {
  if (maps.empty()) return false;
  double min_cov = INFINITY, min_cov_behind = INFINITY, sum_cov = 0, sum_fri = 0;
  int fri_n = 0, lowest_v = -1, lowest_u = -1, water_n = 0;
  std::vector<float> distances;
  for (int y = 0; y < region.mask.rows; ++y)
    for (int x = 0; x < region.mask.cols; ++x) {
      if (!region.mask(y, x)) continue;
      const int u = region.bbox.x + x, v = region.bbox.y + y;
      const std::uint8_t c = maps.pixel_class(v, u);
      if (!has_ground(c)) continue;
      water_n += c == pixel_class::water;
      // The smallest coverage in the same pass (min_ground_coverage_m2 walks a mask alone).
      const double a = maps.coverage_m2(v, u);
      min_cov = std::min(min_cov, a);
      if (!crest_near_side.empty() && !in_runs(crest_near_side, {u, v}))
        min_cov_behind = std::min(min_cov_behind, a);
      sum_cov += a;
      distances.push_back(maps.distance_m(v, u));
      if (!maps.fri.empty()) {
        sum_fri += maps.fri(v, u);
        ++fri_n;
      }
      if (v > lowest_v) {
        lowest_v = v;
        lowest_u = u;
      }
    }
  if (distances.empty()) return false;
  // §5: the conservative area is the smallest pixel's coverage times the pixel count (the sky
  // part of a plume has no coverage of its own; it is counted at the ground's smallest). Our
  // choice: the near ground just below a crest does not count when the region has ground off
  // it. A plume seen just above a nearer crest rises behind it, and the blur of its lower edge,
  // or a cell of Method 2's bins, lays a pixel or two of the crest into its region: read at the
  // crest's coverage, a 7-km plume behind a ridge 0.8 km away measured 1/70 of its area and
  // failed the 30 m^2 in every frame (seed 10's smoke01, docs/EVALUATION.md). A near plume
  // rising from the crest covers near ground farther below it, which still counts.
  region.area_min_m2 =
      (std::isfinite(min_cov_behind) ? min_cov_behind : min_cov) * region.pixel_count;
  region.area_sum_m2 = sum_cov;
  region.ground_pixel_count = int(distances.size());
  region.water_pixel_count = water_n;
  const auto mid = distances.begin() + std::ptrdiff_t(distances.size() / 2);
  std::nth_element(distances.begin(), mid, distances.end());
  region.distance_median_m = *mid;
  region.distance_min_m = *std::min_element(distances.begin(), distances.end());
  region.mean_fri = fri_n ? sum_fri / fri_n : 0.0;
  measure_foot(maps, region, mostly_water(region) ? water_foot_lift_max_m : 0.0);
  set_ground_point(maps, {lowest_u, lowest_v}, region);
  return true;
}

double growth_coverage(const SceneMaps& maps, const Region& region,
                       std::optional<cv::Point> source_px) {
  double coverage_m2 = region.foot_coverage_m2;
  if (region.pixel_count > 0 && region.ground_pixel_count > 0)
    coverage_m2 = std::min(coverage_m2, region.area_min_m2 / region.pixel_count);
  if (source_px && has_ground(maps.pixel_class(source_px->y, source_px->x)))
    coverage_m2 = std::min(coverage_m2, double(maps.coverage_m2(source_px->y, source_px->x)));
  return coverage_m2;
}

AreaPair comparable_areas(int pixels_now, double coverage_now_m2, int pixels_before,
                          double coverage_before_m2) {
  const double coverage_m2 = std::min(coverage_now_m2, coverage_before_m2);
  if (!std::isfinite(coverage_m2)) return {};
  return {pixels_now * coverage_m2, pixels_before * coverage_m2};
}

bool passes_min_area(const Region& region, double largest_area_m2) {
  return std::max(region.area_min_m2, largest_area_m2) >= paper::kMinRegionArea_m2;
}

bool passes_growth(double area_now_m2, double area_before_m2, double dt_s) {
  if (!(dt_s > 0)) return true;
  const double rate_m2_s = (area_now_m2 - area_before_m2) / dt_s;
  const double half_width = paper::kGrowthSigmas * paper::kGrowthSigma_m2_s;
  return rate_m2_s >= paper::kGrowthMean_m2_s - half_width &&
         rate_m2_s <= paper::kGrowthMean_m2_s + half_width;
}

bool passes_fri(const Region& region, const AdaptationParams& params) {
  return region.foot_fri >= params.fri_min;
}

double longest_still_s(double distance_m, double focal_length_px, double cell_px,
                       double outline_cells, const AdaptationParams& params) {
  if (!(focal_length_px > 0 && distance_m > 0 && params.smoke_speed_min_m_s > 0 &&
        outline_cells > 0))
    return INFINITY;
  const double cell_m = cell_px * distance_m / focal_length_px;
  return outline_cells * cell_m / params.smoke_speed_min_m_s;
}

}  // namespace vigil::detect
