#pragma once
// The terrain as the camera sees it: heights lowered by the apparent earth-curvature drop
// (ALGORITHMS.md C.2), so that every ray is a straight line, and a maximum mipmap over them
// (Tevs et al. 2008, ALGORITHMS.md C.3) for hierarchical ray traversal.

#include <vector>

#include "vigil/maps/camera.hpp"
#include "vigil/maps/geodesy.hpp"
#include "vigil/maps/height_field.hpp"

namespace vigil::maps {

enum class RayOutcome { terrain, sky, beyond };

struct RayHit {
  RayOutcome outcome = RayOutcome::beyond;
  double t_m = 0.0;  // distance along the unit direction to the hit, or to where the ray ended
};

class TerrainModel {
 public:
  // The local frame's origin (east 0, north 0) is the point the curvature drop is measured from.
  TerrainModel(HeightField raw, const EarthModel& earth);

  const HeightField& raw() const { return raw_; }
  const HeightField& apparent() const { return apparent_; }
  const EarthModel& earth() const { return earth_; }
  double apparent_max_m() const { return apparent_max_m_; }
  double apparent_min_m() const { return apparent_min_m_; }
  // Highest apparent height at horizontal distances of at least `horizontal_m` from the origin.
  double apparent_max_beyond_m(double horizontal_m) const;
  int mipmap_levels() const { return int(levels_.size()); }

  // Hierarchical traversal of the maximum mipmap with the exact bilinear test at the finest level.
  RayHit cast(const Vec3& origin_m, const Vec3& unit_direction, double max_range_m) const;
  // The reference: the same exact test in every DEM cell the ray crosses (Amanatides-Woo order).
  RayHit cast_dense(const Vec3& origin_m, const Vec3& unit_direction, double max_range_m) const;

 private:
  struct Level {
    int cols = 0, rows = 0;
    std::vector<float> max_m;  // +inf marks a node that contains a no-data post
    float at(int c, int r) const { return max_m[std::size_t(r) * cols + c]; }
  };
  template <bool kHierarchical>
  RayHit march(const Vec3& origin_m, const Vec3& unit_direction, double max_range_m) const;

  HeightField raw_;
  HeightField apparent_;
  EarthModel earth_;
  std::vector<Level> levels_;        // levels_[0]: one node per DEM cell
  std::vector<float> max_beyond_m_;  // per ring of one grid spacing, suffix maxima
  double apparent_max_m_ = 0.0;
  double apparent_min_m_ = 0.0;
};

}  // namespace vigil::maps
