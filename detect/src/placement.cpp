#include "vigil/detect/placement.hpp"

#include "vigil/detect/image_ops.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace vigil::detect {
namespace {

// Columns between two boxes (0 when they overlap in x).
int column_gap_px(const cv::Rect& a, const cv::Rect& b) {
  return std::max({0, b.x - (a.x + a.width), a.x - (b.x + b.width)});
}

// Whether other lies within a plume piece's reach below box: it begins within kPlumePieceGapPx
// below box's lowest row and lies within kPlumePieceGapPx beside it.
bool within_piece_reach(const cv::Rect& box, const cv::Rect& other) {
  return other.y <= box.y + box.height - 1 + kPlumePieceGapPx &&
         column_gap_px(box, other) <= kPlumePieceGapPx;
}

// A ground point on water moves down its column to the first terrain pixel within
// kPlumePieceGapPx, the shore a shore fire's plume rises from (seen against the lake behind it,
// Method 3's water context).
cv::Point onto_land(const SceneMaps& maps, cv::Point p) {
  return land_below_water(maps, p, kPlumePieceGapPx).value_or(p);
}

// Measures a region with no ground pixel as smoke standing where lender stands: its area at
// coverage_m2 per pixel, the lender's distances, risk, foot risk and ground point. Not the
// lender's foot_on_land: the region's own foot is in the sky, and a track counts the frames its
// region stands on land (Track::stood_on_land) to keep that land's risk wherever it goes. Lent,
// it let clouds above a band of change on a near meadow settle on the land in 20 frames and pass
// Method 3's sky context (seed 51's clear17, docs/EVALUATION.md).
void take_measure(const Region& lender, double coverage_m2, Region& sky) {
  sky.area_min_m2 = sky.area_sum_m2 = coverage_m2 * sky.pixel_count;
  sky.distance_min_m = lender.distance_min_m;
  sky.distance_median_m = lender.distance_median_m;
  sky.mean_fri = lender.mean_fri;
  sky.foot_fri = lender.foot_fri;
  sky.foot_coverage_m2 = std::min(lender.foot_coverage_m2, coverage_m2);
  sky.ground_px = lender.ground_px;
  sky.ground_distance_m = lender.ground_distance_m;
  sky.lat_deg = lender.lat_deg;
  sky.lon_deg = lender.lon_deg;
}

}  // namespace

std::optional<cv::Point> land_below_water(const SceneMaps& maps, cv::Point p, int reach_px) {
  if (maps.pixel_class(p.y, p.x) != pixel_class::water) return std::nullopt;
  const int last_v = std::min(p.y + reach_px, maps.pixel_class.rows - 1);
  for (int v = p.y + 1; v <= last_v; ++v) {
    const std::uint8_t c = maps.pixel_class(v, p.x);
    if (c == pixel_class::terrain) return cv::Point(p.x, v);
    if (c != pixel_class::water) break;
  }
  return std::nullopt;
}

bool mostly_water(const Region& region) {
  return region.water_pixel_count > region.ground_pixel_count - region.water_pixel_count;
}

void set_ground_point(const SceneMaps& maps, cv::Point p, Region& region) {
  region.ground_px = p;
  region.ground_distance_m = maps.distance_m(p.y, p.x);
  if (!maps.lat_deg.empty() && !maps.lon_deg.empty()) {
    region.lat_deg = maps.lat_deg(p.y, p.x);
    region.lon_deg = maps.lon_deg(p.y, p.x);
  }
}

std::vector<std::optional<std::size_t>> measure_sky_pieces(std::vector<Region>& regions,
                                                           std::vector<bool>& measured) {
  const std::vector<bool> own = measured;  // lenders: regions measured from their own pixels
  std::vector<std::optional<std::size_t>> lender(regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (own[i]) continue;
    const cv::Rect& box = regions[i].bbox;
    const int bottom_v = box.y + box.height - 1;
    std::optional<std::size_t> below;
    for (std::size_t j = 0; j < regions.size(); ++j) {
      const Region& piece = regions[j];
      if (!own[j] || !piece.ground_px || mostly_water(piece) || piece.pixel_count <= 0 ||
          piece.ground_px->y <= bottom_v || !within_piece_reach(box, piece.bbox))
        continue;
      if (!below || piece.ground_px->y > regions[*below].ground_px->y) below = j;
    }
    if (!below) continue;
    const Region& piece = regions[*below];
    take_measure(piece, piece.area_min_m2 / piece.pixel_count, regions[i]);
    measured[i] = true;
    lender[i] = below;
  }
  return lender;
}

std::vector<double> plume_areas_m2(const std::vector<Region>& regions,
                                   const std::vector<std::optional<std::size_t>>& lender) {
  std::vector<double> base_total_m2(regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i)
    base_total_m2[lender[i].value_or(i)] += regions[i].area_min_m2;
  std::vector<double> area_m2(regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i)
    area_m2[i] = base_total_m2[lender[i].value_or(i)];
  return area_m2;
}

void measure_on_skyline(const SceneMaps& maps, std::vector<Region>& regions,
                        std::vector<bool>& measured, int gap_px) {
  if (maps.empty() || gap_px <= 0) return;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (measured[i]) continue;
    Region& r = regions[i];
    std::optional<cv::Point> skyline;  // the terrain pixel of the smallest coverage found
    any_column_foot(r.mask, [&](int x, int y) {
      const int u = r.bbox.x + x;
      const int last_v = std::min(r.bbox.y + y + gap_px, maps.pixel_class.rows - 1);
      for (int v = r.bbox.y + y + 1; v <= last_v; ++v) {
        const std::uint8_t c = maps.pixel_class(v, u);
        if (c == pixel_class::terrain &&
            (!skyline || maps.coverage_m2(v, u) < maps.coverage_m2(skyline->y, skyline->x)))
          skyline = cv::Point(u, v);
        if (has_ground(c)) break;  // the first ground below, land or water
      }
      return false;  // every column
    });
    if (!skyline) continue;
    // The skyline's pixel as a region of one, to lend its measure.
    Region ground;
    ground.foot_coverage_m2 = maps.coverage_m2(skyline->y, skyline->x);
    ground.distance_min_m = ground.distance_median_m = maps.distance_m(skyline->y, skyline->x);
    ground.mean_fri = ground.foot_fri =
        maps.fri.empty() ? 0.0 : double(maps.fri(skyline->y, skyline->x));
    set_ground_point(maps, *skyline, ground);
    take_measure(ground, ground.foot_coverage_m2, r);
    measured[i] = true;
  }
}

void place_ground_points(const SceneMaps& maps, std::vector<Region>& regions,
                         const std::vector<std::optional<cv::Point>>& track_lowest) {
  if (maps.empty()) return;
  // The regions' own ground points: each chain follows these, not the ones already moved.
  std::vector<std::optional<cv::Point>> own(regions.size());
  std::vector<bool> on_water(regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i) {
    own[i] = regions[i].ground_px;
    on_water[i] = own[i] && mostly_water(regions[i]);
  }
  const auto distance_at = [&](cv::Point p) { return maps.distance_m(p.y, p.x); };
  // The region whose ground point is the next lower and nearer piece of region at's plume.
  const auto piece_below = [&](std::size_t at) {
    const cv::Rect& box = regions[at].bbox;
    std::optional<std::size_t> below;
    for (std::size_t j = 0; j < regions.size(); ++j) {
      if (j == at || !own[j] || on_water[j]) continue;
      const cv::Rect& other = regions[j].bbox;
      if (own[j]->y <= own[at]->y || !within_piece_reach(box, other) ||
          !(distance_at(*own[j]) < distance_at(*own[at])))
        continue;
      if (!below || own[j]->y > own[*below]->y) below = j;
    }
    return below;
  };
  // Where each region's chain ends, once known: chains share their tails, so a frame of many
  // regions costs one search per region, not one per step.
  std::vector<std::optional<std::size_t>> chain_end(regions.size());
  const auto end_of_chain = [&](std::size_t from) {
    std::vector<std::size_t> path;
    std::size_t at = from;
    // Each step goes to a strictly lower ground point, so the chain ends.
    while (!chain_end[at]) {
      path.push_back(at);
      const auto below = piece_below(at);
      if (!below) {
        chain_end[at] = at;
        break;
      }
      at = *below;
    }
    for (const std::size_t p : path)
      chain_end[p] = chain_end[at];
    return *chain_end[from];
  };
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (!own[i]) continue;
    cv::Point ground = *own[i];
    // A region seen against the lake rises from the shore below it (onto_land), not from a
    // piece or an earlier foot, which glitter next to it would lend it.
    if (!on_water[i]) {
      ground = *own[end_of_chain(i)];
      if (i < track_lowest.size() && track_lowest[i] && track_lowest[i]->y > ground.y)
        ground = *track_lowest[i];
    }
    ground = onto_land(maps, ground);
    if (ground != *own[i]) set_ground_point(maps, ground, regions[i]);
  }
}

}  // namespace vigil::detect
