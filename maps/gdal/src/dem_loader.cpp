#include "vigil/maps/dem_loader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "raster_sampler.hpp"

namespace vigil::maps {
namespace {

using detail::RasterSampler;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A grid of at most ~4096 x 4096 posts keeps the terrain of a 40 km range under 100 MB.
constexpr double kMaxPostsAcross = 4096.0;
// Exact transformations every 8 posts, bilinear in between (see GridLattice).
constexpr int kLatticeStepPosts = 8;

std::vector<RasterSampler> open_all(const std::vector<std::string>& paths) {
  if (paths.empty()) throw InputError("no DEM given");
  std::vector<RasterSampler> rasters;
  rasters.reserve(paths.size());
  for (const auto& p : paths)
    rasters.emplace_back(p);
  return rasters;
}

// Metres between neighbouring posts of a raster near a point (the finer of its two axes).
double native_spacing_m(const RasterSampler& r, const LocalFrame& frame, double lat, double lon) {
  const Eigen::Vector2d p = r.pixel_of(lat, lon);
  const auto a = r.geodetic_of(p.x(), p.y()), b = r.geodetic_of(p.x() + 1, p.y()),
             c = r.geodetic_of(p.x(), p.y() + 1);
  const auto ea = frame.forward(a.x(), a.y()), eb = frame.forward(b.x(), b.y()),
             ec = frame.forward(c.x(), c.y());
  return std::min((eb - ea).norm(), (ec - ea).norm());
}

// Reads into memory the part of a raster that the grid covers.
void load_covered_window(RasterSampler& r, const GridLattice& pixels, const GridSpec& grid) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  const int step = std::max(1, grid.cols / 64);
  for (int row = 0; row < grid.rows; row += step) {
    for (int col = 0; col < grid.cols; col += step) {
      for (const auto& [c, rr] :
           {std::pair{col, row}, std::pair{grid.cols - 1, row}, std::pair{col, grid.rows - 1}}) {
        const auto p = pixels.at(grid.east_of(c), grid.north_of(rr));
        if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
        x0 = std::min(x0, p.x());
        y0 = std::min(y0, p.y());
        x1 = std::max(x1, p.x());
        y1 = std::max(y1, p.y());
      }
    }
  }
  if (x0 > x1) return r.load_window(0, 0, -1, -1);
  const auto clamp_index = [](double v) { return int(std::clamp(v, -1e6, 1e6)); };
  r.load_window(clamp_index(std::floor(x0)) - 2, clamp_index(std::floor(y0)) - 2,
                clamp_index(std::ceil(x1)) + 2, clamp_index(std::ceil(y1)) + 2);
}

GridLattice pixel_lattice(const RasterSampler& r, const LocalFrame& frame, const GridSpec& grid) {
  return GridLattice(grid, kLatticeStepPosts, [&](double e, double n) {
    const auto geo = frame.reverse(e, n);
    return r.pixel_of(geo.x(), geo.y());
  });
}

std::string describe_bounds(const RasterSampler& r) {
  const auto a = r.geodetic_of(-0.5, -0.5), b = r.geodetic_of(r.width() - 0.5, r.height() - 0.5);
  std::ostringstream s;
  s.precision(6);
  s << r.path() << " (lat " << std::min(a.x(), b.x()) << ".." << std::max(a.x(), b.x()) << ", lon "
    << std::min(a.y(), b.y()) << ".." << std::max(a.y(), b.y()) << ")";
  return s.str();
}

std::optional<double> sample_first(std::vector<RasterSampler>& rasters, double lat, double lon) {
  for (auto& r : rasters) {
    const auto p = r.pixel_of(lat, lon);
    if (!std::isfinite(p.x())) continue;
    r.load_window(int(std::floor(p.x())) - 1, int(std::floor(p.y())) - 1,
                  int(std::floor(p.x())) + 2, int(std::floor(p.y())) + 2);
    const double h = r.bilinear(p.x(), p.y());
    if (std::isfinite(h)) return h;
  }
  return std::nullopt;
}

}  // namespace

SiteTerrain load_site_terrain(const std::vector<std::string>& dem_paths, double site_lat_deg,
                              double site_lon_deg, const TerrainLoadOptions& options) {
  auto rasters = open_all(dem_paths);
  if (!sample_first(rasters, site_lat_deg, site_lon_deg)) {
    std::ostringstream s;
    s << "site (lat " << site_lat_deg << ", lon " << site_lon_deg << ") lies outside every DEM:";
    for (const auto& r : rasters)
      s << " " << describe_bounds(r) << ";";
    throw InputError(s.str());
  }
  const LocalFrame frame(site_lat_deg, site_lon_deg);

  double spacing = options.grid_spacing_m;
  if (!(spacing > 0.0)) {
    spacing = std::numeric_limits<double>::infinity();
    for (const auto& r : rasters) {
      const double s = native_spacing_m(r, frame, site_lat_deg, site_lon_deg);
      if (std::isfinite(s) && s > 0.0) spacing = std::min(spacing, s);
    }
    spacing = std::max(spacing, 2.0 * options.max_range_m / kMaxPostsAcross);
  }
  const int half = int(std::ceil(options.max_range_m / spacing)) + 1;
  GridSpec grid{-half * spacing, -half * spacing, spacing, 2 * half + 1, 2 * half + 1};

  std::vector<GridLattice> lattices;
  for (auto& r : rasters) {
    lattices.push_back(pixel_lattice(r, frame, grid));
    load_covered_window(r, lattices.back(), grid);
  }
  HeightField heights(grid, kNoData);
#pragma omp parallel for schedule(static)
  for (int row = 0; row < grid.rows; ++row) {
    for (int col = 0; col < grid.cols; ++col) {
      const double e = grid.east_of(col), n = grid.north_of(row);
      for (std::size_t k = 0; k < rasters.size(); ++k) {
        const auto p = lattices[k].at(e, n);
        const double h = rasters[k].bilinear(p.x(), p.y());
        if (std::isfinite(h)) {
          heights.at(col, row) = float(h);
          break;
        }
      }
    }
  }

  std::ostringstream source;
  for (std::size_t k = 0; k < dem_paths.size(); ++k)
    source << (k ? ";" : "") << dem_paths[k];
  EarthModel earth = options.earth;
  earth.radius_m = gaussian_radius_m(site_lat_deg);
  SiteTerrain terrain =
      make_site_terrain(site_lat_deg, site_lon_deg, std::move(heights), earth, source.str());

  if (options.water_raster) {
    RasterSampler water(*options.water_raster);
    const GridLattice lattice = pixel_lattice(water, frame, grid);
    load_covered_window(water, lattice, grid);
    terrain.water.assign(grid.size(), 0);
    for (int row = 0; row < grid.rows; ++row) {
      for (int col = 0; col < grid.cols; ++col) {
        const auto p = lattice.at(grid.east_of(col), grid.north_of(row));
        const double v = water.nearest(p.x(), p.y());
        terrain.water[std::size_t(row) * grid.cols + col] = std::isfinite(v) && v != 0.0;
      }
    }
  }
  return terrain;
}

}  // namespace vigil::maps
