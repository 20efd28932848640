#pragma once
// A regular metric grid of heights in the camera-centred local frame.

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace vigil::maps {

// Post (col, row) stands at east = origin_east_m + col * spacing_m and
// north = origin_north_m + row * spacing_m (rows grow northwards).
struct GridSpec {
  double origin_east_m = 0.0;
  double origin_north_m = 0.0;
  double spacing_m = 1.0;
  int cols = 0;
  int rows = 0;

  double col_of(double east_m) const { return (east_m - origin_east_m) / spacing_m; }
  double row_of(double north_m) const { return (north_m - origin_north_m) / spacing_m; }
  double east_of(double col) const { return origin_east_m + col * spacing_m; }
  double north_of(double row) const { return origin_north_m + row * spacing_m; }
  std::size_t size() const { return std::size_t(cols) * std::size_t(rows); }
};

inline constexpr float kNoData = std::numeric_limits<float>::quiet_NaN();

struct HeightField {
  GridSpec grid;
  std::vector<float> heights_m;  // row-major, row 0 southernmost; NaN where there is no data

  HeightField() = default;
  HeightField(const GridSpec& spec, float fill);
  float at(int col, int row) const { return heights_m[std::size_t(row) * grid.cols + col]; }
  float& at(int col, int row) { return heights_m[std::size_t(row) * grid.cols + col]; }
  // Bilinear height at a metric position; NaN outside the grid or next to a no-data post.
  double bilinear(double east_m, double north_m) const;
};

// A smooth 2-vector function of (east, north) evaluated exactly on every `step`-th post and
// interpolated bilinearly in between. For the geodetic and map-projection conversions of a
// local frame the interpolation error over a few hundred metres is millimetres (tested),
// and it turns millions of geodesic computations into thousands.
class GridLattice {
 public:
  using Function = std::function<Eigen::Vector2d(double east_m, double north_m)>;
  GridLattice() = default;
  GridLattice(const GridSpec& grid, int step_posts, const Function& exact);
  Eigen::Vector2d at(double east_m, double north_m) const;

 private:
  GridSpec nodes_;  // node spacing = step * grid spacing
  std::vector<Eigen::Vector2d> values_;
};

}  // namespace vigil::maps
