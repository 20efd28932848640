#include "vigil/detect/placement.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>

namespace vigil::detect {
namespace {

// Columns between two boxes (0 when they overlap in x).
int column_gap_px(const cv::Rect& a, const cv::Rect& b) {
  return std::max({0, b.x - (a.x + a.width), a.x - (b.x + b.width)});
}

}  // namespace

void set_ground_point(const SceneMaps& maps, cv::Point p, Region& region) {
  region.ground_px = p;
  region.ground_distance_m = maps.distance_m(p.y, p.x);
  if (!maps.lat_deg.empty() && !maps.lon_deg.empty()) {
    region.lat_deg = maps.lat_deg(p.y, p.x);
    region.lon_deg = maps.lon_deg(p.y, p.x);
  }
}

void place_ground_points(const SceneMaps& maps, std::vector<Region>& regions,
                         const std::vector<std::optional<cv::Point>>& track_lowest) {
  if (maps.empty()) return;
  // The regions' own ground points: each chain follows these, not the ones already moved.
  std::vector<std::optional<cv::Point>> own(regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i)
    own[i] = regions[i].ground_px;
  const auto distance_at = [&](cv::Point p) { return maps.distance_m(p.y, p.x); };
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (!own[i]) continue;
    std::size_t at = i;
    // Each step goes to a strictly lower ground point, so the chain ends.
    for (;;) {
      const cv::Rect& box = regions[at].bbox;
      std::optional<std::size_t> below;
      for (std::size_t j = 0; j < regions.size(); ++j) {
        if (j == at || !own[j]) continue;
        const cv::Rect& other = regions[j].bbox;
        if (own[j]->y <= own[at]->y || other.y > box.y + box.height - 1 + kPlumePieceGapPx ||
            column_gap_px(box, other) > kPlumePieceGapPx ||
            !(distance_at(*own[j]) < distance_at(*own[at])))
          continue;
        if (!below || own[j]->y > own[*below]->y) below = j;
      }
      if (!below) break;
      at = *below;
    }
    cv::Point ground = *own[at];
    if (i < track_lowest.size() && track_lowest[i] && track_lowest[i]->y > ground.y)
      ground = *track_lowest[i];
    if (ground != *own[i]) set_ground_point(maps, ground, regions[i]);
  }
}

}  // namespace vigil::detect
