#include "vigil/maps/terrain_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace vigil::maps {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A ray in grid units: x, y in DEM cells (post spacing), z in metres, per metre of t.
struct GridRay {
  double ox, oy, oz;
  double dx, dy, dz;
  double z(double t) const { return oz + dz * t; }
};

// Smallest t in [t0, t1] where the ray meets the bilinear surface of cell (c, r), if any.
// Along the ray the bilinear height is a quadratic in t, so the intersection is solved exactly.
std::optional<double> intersect_cell(const HeightField& hf, int c, int r, const GridRay& ray,
                                     double t0, double t1) {
  const double h00 = hf.at(c, r), h10 = hf.at(c + 1, r), h01 = hf.at(c, r + 1),
               h11 = hf.at(c + 1, r + 1);
  const double a0 = ray.ox + ray.dx * t0 - c, b0 = ray.oy + ray.dy * t0 - r;
  const double cross = h00 - h10 - h01 + h11;
  const double h_at0 = h00 + (h10 - h00) * a0 + (h01 - h00) * b0 + cross * a0 * b0;
  const double h_slope =
      (h10 - h00) * ray.dx + (h01 - h00) * ray.dy + cross * (a0 * ray.dy + b0 * ray.dx);
  const double h_curve = cross * ray.dx * ray.dy;
  // f(tau) = z(t0 + tau) - h(t0 + tau) = q0 + q1 tau + q2 tau^2; the ray is above while f > 0.
  const double q0 = ray.z(t0) - h_at0, q1 = ray.dz - h_slope, q2 = -h_curve;
  if (q0 <= 0.0) return t0;
  const double span = t1 - t0;
  double root = kInf;
  if (std::abs(q2) * span <= 1e-12 * (std::abs(q1) + std::abs(q0) / std::max(span, 1e-300))) {
    if (q1 < 0.0) root = -q0 / q1;
  } else {
    const double disc = q1 * q1 - 4.0 * q2 * q0;
    if (disc >= 0.0) {
      const double q = -0.5 * (q1 + std::copysign(std::sqrt(disc), q1));
      const double r1 = q / q2, r2 = (q != 0.0) ? q0 / q : kInf;
      for (double candidate : {r1, r2})
        if (candidate >= 0.0 && candidate < root) root = candidate;
    }
  }
  if (root <= span) return t0 + root;
  return std::nullopt;
}

// Parameter interval [t_enter, t_exit] of the ray inside [lo, hi] along one axis.
void clip_axis(double o, double d, double lo, double hi, double& t_enter, double& t_exit) {
  if (d == 0.0) {
    if (o < lo || o > hi) t_exit = -kInf;
    return;
  }
  double ta = (lo - o) / d, tb = (hi - o) / d;
  if (ta > tb) std::swap(ta, tb);
  t_enter = std::max(t_enter, ta);
  t_exit = std::min(t_exit, tb);
}

}  // namespace

TerrainModel::TerrainModel(HeightField raw, const EarthModel& earth)
    : raw_(std::move(raw)), apparent_(raw_), earth_(earth) {
  const GridSpec& g = raw_.grid;
  if (g.cols < 2 || g.rows < 2)
    throw std::invalid_argument("terrain grid needs at least 2x2 posts");
  apparent_max_m_ = -kInf;
  apparent_min_m_ = kInf;
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      float& h = apparent_.at(c, r);
      if (std::isnan(h)) continue;
      h = float(h - earth_.apparent_drop_m(std::hypot(g.east_of(c), g.north_of(r))));
      apparent_max_m_ = std::max(apparent_max_m_, double(h));
      apparent_min_m_ = std::min(apparent_min_m_, double(h));
    }
  }
  if (!std::isfinite(apparent_max_m_)) throw std::invalid_argument("terrain has no valid height");
  max_beyond_m_.assign(std::size_t(std::hypot(g.cols, g.rows)) + 2,
                       -std::numeric_limits<float>::infinity());
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const float h = apparent_.at(c, r);
      if (std::isnan(h)) continue;
      const auto ring = std::size_t(std::hypot(g.east_of(c), g.north_of(r)) / g.spacing_m);
      max_beyond_m_[ring] = std::max(max_beyond_m_[ring], h);
    }
  for (std::size_t ring = max_beyond_m_.size() - 1; ring-- > 0;)
    max_beyond_m_[ring] = std::max(max_beyond_m_[ring], max_beyond_m_[ring + 1]);

  Level base{g.cols - 1, g.rows - 1, {}};
  base.max_m.resize(std::size_t(base.cols) * base.rows);
  for (int r = 0; r < base.rows; ++r) {
    for (int c = 0; c < base.cols; ++c) {
      const float h[4] = {apparent_.at(c, r), apparent_.at(c + 1, r), apparent_.at(c, r + 1),
                          apparent_.at(c + 1, r + 1)};
      float m = h[0];
      bool missing = false;
      for (float v : h) {
        missing = missing || std::isnan(v);
        m = std::max(m, v);
      }
      base.max_m[std::size_t(r) * base.cols + c] =
          missing ? std::numeric_limits<float>::infinity() : m;
    }
  }
  levels_.push_back(std::move(base));
  while (levels_.back().cols > 1 || levels_.back().rows > 1) {
    const Level& fine = levels_.back();
    Level coarse{(fine.cols + 1) / 2, (fine.rows + 1) / 2, {}};
    coarse.max_m.resize(std::size_t(coarse.cols) * coarse.rows);
    for (int r = 0; r < coarse.rows; ++r) {
      for (int c = 0; c < coarse.cols; ++c) {
        float m = -std::numeric_limits<float>::infinity();
        for (int rr = 2 * r; rr < std::min(2 * r + 2, fine.rows); ++rr)
          for (int cc = 2 * c; cc < std::min(2 * c + 2, fine.cols); ++cc)
            m = std::max(m, fine.at(cc, rr));
        coarse.max_m[std::size_t(r) * coarse.cols + c] = m;
      }
    }
    levels_.push_back(std::move(coarse));
  }
}

double TerrainModel::apparent_max_beyond_m(double horizontal_m) const {
  // One ring nearer than the point itself: the cell being left may still rise above the ray.
  const double ring = std::floor(horizontal_m / apparent_.grid.spacing_m) - 1.0;
  return max_beyond_m_[std::size_t(std::clamp(ring, 0.0, double(max_beyond_m_.size() - 1)))];
}

RayHit TerrainModel::cast(const Vec3& o, const Vec3& d, double max_range_m) const {
  return march<true>(o, d, max_range_m);
}
RayHit TerrainModel::cast_dense(const Vec3& o, const Vec3& d, double max_range_m) const {
  return march<false>(o, d, max_range_m);
}

template <bool kHierarchical>
RayHit TerrainModel::march(const Vec3& o, const Vec3& d, double max_range_m) const {
  const GridSpec& g = apparent_.grid;
  const GridRay ray{g.col_of(o.x()),     g.row_of(o.y()),     o.z(),
                    d.x() / g.spacing_m, d.y() / g.spacing_m, d.z()};
  const int cells_x = g.cols - 1, cells_y = g.rows - 1;

  // The ray's useful interval: inside the grid, within the horizontal range, above the lowest
  // terrain.
  double t = 0.0, t_end = kInf;
  clip_axis(ray.ox, ray.dx, 0.0, cells_x, t, t_end);
  clip_axis(ray.oy, ray.dy, 0.0, cells_y, t, t_end);
  const double horizontal = std::hypot(d.x(), d.y());
  if (horizontal > 0.0) t_end = std::min(t_end, max_range_m / horizontal);
  // Below the lowest terrain nothing more can be hit (a little slack keeps a hit exactly there).
  if (d.z() < 0.0) t_end = std::min(t_end, (o.z() - apparent_min_m_ + 1e-3) / -d.z());

  // Where a ray ends without a hit: sky if it does not descend and clears every height of the
  // terrain farther out, otherwise beyond (it leaves the DEM, the range or the data while
  // something could still be there).
  auto ended = [&](double t_stop) {
    const double horizontal_m = t_stop * horizontal;
    const bool clears = d.z() >= 0.0 && ray.z(t_stop) > apparent_max_beyond_m(horizontal_m);
    return RayHit{clears ? RayOutcome::sky : RayOutcome::beyond, t_stop};
  };
  if (!(t < t_end)) return ended(std::max(t, 0.0));

  const double nudge = 1e-7 / std::max({std::abs(ray.dx), std::abs(ray.dy), 1e-12});
  const int top = kHierarchical ? int(levels_.size()) - 1 : 0;
  int level = top;
  while (t < t_end) {
    const double px = ray.ox + ray.dx * (t + nudge), py = ray.oy + ray.dy * (t + nudge);
    const int cell_x = std::clamp(int(std::floor(px)), 0, cells_x - 1);
    const int cell_y = std::clamp(int(std::floor(py)), 0, cells_y - 1);
    const int node_x = cell_x >> level, node_y = cell_y >> level;
    const double x_lo = double(node_x << level),
                 x_hi = std::min(double((node_x + 1) << level), double(cells_x));
    const double y_lo = double(node_y << level),
                 y_hi = std::min(double((node_y + 1) << level), double(cells_y));
    double t_exit = t_end;
    if (ray.dx > 0.0) t_exit = std::min(t_exit, (x_hi - ray.ox) / ray.dx);
    if (ray.dx < 0.0) t_exit = std::min(t_exit, (x_lo - ray.ox) / ray.dx);
    if (ray.dy > 0.0) t_exit = std::min(t_exit, (y_hi - ray.oy) / ray.dy);
    if (ray.dy < 0.0) t_exit = std::min(t_exit, (y_lo - ray.oy) / ray.dy);
    t_exit = std::max(t_exit, t + nudge);

    const float node_max = levels_[level].at(node_x, node_y);
    if (kHierarchical && std::min(ray.z(t), ray.z(t_exit)) > node_max) {
      t = t_exit;  // the ray passes above everything in this node
      level = std::min(level + 1, top);
      continue;
    }
    if (level > 0) {
      --level;
      continue;
    }
    if (std::isinf(node_max)) return ended(t);  // a cell with no data
    if (auto hit = intersect_cell(apparent_, cell_x, cell_y, ray, t, std::min(t_exit, t_end)))
      return RayHit{RayOutcome::terrain, *hit};
    t = t_exit;
  }
  return ended(t_end);
}

template RayHit TerrainModel::march<true>(const Vec3&, const Vec3&, double) const;
template RayHit TerrainModel::march<false>(const Vec3&, const Vec3&, double) const;

}  // namespace vigil::maps
