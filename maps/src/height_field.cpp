#include "vigil/maps/height_field.hpp"

#include <algorithm>

namespace vigil::maps {

HeightField::HeightField(const GridSpec& spec, float fill)
    : grid(spec), heights_m(spec.size(), fill) {}

double HeightField::bilinear(double east_m, double north_m) const {
  const double x = grid.col_of(east_m), y = grid.row_of(north_m);
  if (!(x >= 0.0 && y >= 0.0 && x <= grid.cols - 1 && y <= grid.rows - 1))
    return std::numeric_limits<double>::quiet_NaN();
  const int c = std::min(int(x), grid.cols - 2), r = std::min(int(y), grid.rows - 2);
  const double a = x - c, b = y - r;
  const double h00 = at(c, r), h10 = at(c + 1, r), h01 = at(c, r + 1), h11 = at(c + 1, r + 1);
  return h00 * (1 - a) * (1 - b) + h10 * a * (1 - b) + h01 * (1 - a) * b + h11 * a * b;
}

GridLattice::GridLattice(const GridSpec& grid, int step_posts, const Function& exact) {
  nodes_.origin_east_m = grid.origin_east_m;
  nodes_.origin_north_m = grid.origin_north_m;
  nodes_.spacing_m = grid.spacing_m * step_posts;
  nodes_.cols = (grid.cols - 1 + step_posts - 1) / step_posts + 1;
  nodes_.rows = (grid.rows - 1 + step_posts - 1) / step_posts + 1;
  values_.resize(nodes_.size());
  for (int r = 0; r < nodes_.rows; ++r)
    for (int c = 0; c < nodes_.cols; ++c)
      values_[std::size_t(r) * nodes_.cols + c] = exact(nodes_.east_of(c), nodes_.north_of(r));
}

Eigen::Vector2d GridLattice::at(double east_m, double north_m) const {
  const double x = std::clamp(nodes_.col_of(east_m), 0.0, double(nodes_.cols - 1));
  const double y = std::clamp(nodes_.row_of(north_m), 0.0, double(nodes_.rows - 1));
  const int c = std::min(int(x), nodes_.cols - 2), r = std::min(int(y), nodes_.rows - 2);
  const double a = x - c, b = y - r;
  auto v = [&](int cc, int rr) { return values_[std::size_t(rr) * nodes_.cols + cc]; };
  return v(c, r) * ((1 - a) * (1 - b)) + v(c + 1, r) * (a * (1 - b)) + v(c, r + 1) * ((1 - a) * b) +
         v(c + 1, r + 1) * (a * b);
}

}  // namespace vigil::maps
