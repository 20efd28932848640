#include "vigil/maps/fire_risk_layers.hpp"

#include <ogrsf_frmts.h>

#include <cmath>
#include <limits>
#include <memory>

#include "raster_sampler.hpp"
#include "vigil/maps/dem_loader.hpp"

namespace vigil::maps {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr int kLatticeStep = 8;

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};

// Every geometry of every layer of a vector dataset, in the local frame.
struct LocalGeometries {
  std::vector<std::vector<Eigen::Vector2d>> lines;                  // linestrings and points
  std::vector<std::vector<std::vector<Eigen::Vector2d>>> polygons;  // rings
};

void collect(const OGRGeometry* g, OGRCoordinateTransformation* to_wgs84, const LocalFrame& frame,
             LocalGeometries& out) {
  if (!g) return;
  auto local = [&](double x, double y) {
    if (to_wgs84) to_wgs84->Transform(1, &x, &y);
    return frame.forward(y, x);
  };
  auto ring_of = [&](const OGRSimpleCurve* curve) {
    std::vector<Eigen::Vector2d> ring;
    for (int i = 0; i < curve->getNumPoints(); ++i)
      ring.push_back(local(curve->getX(i), curve->getY(i)));
    return ring;
  };
  switch (wkbFlatten(g->getGeometryType())) {
    case wkbPoint: {
      const auto* p = g->toPoint();
      out.lines.push_back({local(p->getX(), p->getY())});
      break;
    }
    case wkbLineString:
      out.lines.push_back(ring_of(g->toLineString()));
      break;
    case wkbPolygon: {
      const auto* poly = g->toPolygon();
      std::vector<std::vector<Eigen::Vector2d>> rings;
      for (const auto* ring : *poly)
        rings.push_back(ring_of(ring));
      out.polygons.push_back(rings);
      for (const auto& r : rings)
        out.lines.push_back(r);  // the boundary counts too
      break;
    }
    default:
      if (const auto* collection = dynamic_cast<const OGRGeometryCollection*>(g))
        for (const auto* part : *collection)
          collect(part, to_wgs84, frame, out);
  }
}

LocalGeometries read_vectors(const std::string& path, const LocalFrame& frame) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset, DatasetCloser> d(GDALDataset::Open(
      path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!d) throw InputError(path + ": cannot read as vector data: " + CPLGetLastErrorMsg());
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  LocalGeometries out;
  for (OGRLayer* layer : d->GetLayers()) {
    std::unique_ptr<OGRCoordinateTransformation> to_wgs84;
    if (const OGRSpatialReference* srs = layer->GetSpatialRef()) {
      OGRSpatialReference source(*srs);
      source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      to_wgs84.reset(OGRCreateCoordinateTransformation(&source, &wgs84));
      if (!to_wgs84) throw InputError(path + ": no transformation from its CRS to WGS84");
    }
    for (auto& feature : *layer)
      collect(feature->GetGeometryRef(), to_wgs84.get(), frame, out);
  }
  return out;
}

std::vector<float> distance_to_vectors(const std::string& path, const LocalFrame& frame,
                                       const GridSpec& grid) {
  const LocalGeometries geometries = read_vectors(path, frame);
  std::vector<std::uint8_t> mask(grid.size(), 0);
  for (const auto& line : geometries.lines)
    rasterize_polyline(grid, line, mask);
  for (const auto& polygon : geometries.polygons)
    rasterize_polygon(grid, polygon, mask);
  return distance_to_mask(grid, mask);
}

}  // namespace

GeoRaster build_static_fire_risk(const FireRiskLayers& layers, double lat, double lon,
                                 double range_m) {
  const LocalFrame frame(lat, lon);
  const double spacing = layers.resolution_m;
  const int half = int(std::ceil(range_m / spacing)) + 1;
  const GridSpec grid{-half * spacing, -half * spacing, spacing, 2 * half + 1, 2 * half + 1};
  const GridLattice geodetic(grid, kLatticeStep,
                             [&](double e, double n) { return frame.reverse(e, n); });
  std::vector<RiskCell> cells(grid.size());
  for (auto& c : cells)
    for (double& v : c.values)
      v = std::numeric_limits<double>::quiet_NaN();
  auto set = [&](RiskInput input, const std::vector<float>& values) {
    for (std::size_t k = 0; k < cells.size(); ++k)
      cells[k].values[int(input)] = values[k];
  };

  if (layers.fuel_raster) {
    detail::RasterSampler fuel(*layers.fuel_raster);
    const GridLattice pixels(grid, kLatticeStep, [&](double e, double n) {
      const auto g = frame.reverse(e, n);
      return fuel.pixel_of(g.x(), g.y());
    });
    fuel.load_window(0, 0, fuel.width() - 1, fuel.height() - 1);
    std::vector<float> hazard(grid.size(), kNaNf);
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        const auto p = pixels.at(grid.east_of(c), grid.north_of(r));
        const double cls = fuel.nearest(p.x(), p.y());
        if (std::isnan(cls)) continue;
        const auto it = layers.fuel_hazard.find(std::lround(cls));
        if (it == layers.fuel_hazard.end())
          throw InputError(*layers.fuel_raster + ": fuel class " +
                           std::to_string(std::lround(cls)) + " has no hazard in the layers file");
        hazard[std::size_t(r) * grid.cols + c] = float(it->second);
      }
    set(RiskInput::fuel, hazard);
  }
  if (!layers.dem_paths.empty()) {
    TerrainLoadOptions load;
    load.max_range_m = range_m;
    load.grid_spacing_m = spacing;
    const SiteTerrain terrain = load_site_terrain(layers.dem_paths, lat, lon, load);
    std::vector<float> slope, aspect;
    slope_aspect(terrain.model.raw(), slope, aspect);
    set(RiskInput::slope, slope);
    set(RiskInput::aspect, aspect);
    set(RiskInput::elevation, terrain.model.raw().heights_m);
  }
  if (layers.roads) set(RiskInput::roads, distance_to_vectors(*layers.roads, frame, grid));
  if (layers.settlements)
    set(RiskInput::settlements, distance_to_vectors(*layers.settlements, frame, grid));
  if (layers.fire_history) {
    std::vector<Eigen::Vector2d> points;
    for (const auto& line : read_vectors(*layers.fire_history, frame).lines)
      points.insert(points.end(), line.begin(), line.end());
    set(RiskInput::history, kernel_density(grid, points, layers.history_bandwidth_m));
  }

  HeightField risk(grid, kNaNf);
  std::vector<std::uint8_t> defaulted(grid.size(), 0);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    for (double& v : cells[k].values)
      if (std::isinf(v)) v = std::numeric_limits<double>::max();  // no vector at all: far away
    risk.heights_m[k] = float(static_fire_risk(cells[k], layers.model, &defaulted[k]));
  }

  // Onto a geographic grid with about the same cell size, covering the local grid.
  GeoRaster out;
  const double m_per_deg_lat = 111320.0, m_per_deg_lon = 111320.0 * std::cos(lat * M_PI / 180.0);
  out.dlat_deg = spacing / m_per_deg_lat;
  out.dlon_deg = spacing / m_per_deg_lon;
  out.lat0_deg = lat + half * spacing / m_per_deg_lat;
  out.lon0_deg = lon - half * spacing / m_per_deg_lon;
  out.cols = out.rows = 2 * half + 1;
  out.values.assign(std::size_t(out.cols) * out.rows, kNaNf);
  out.flags.assign(out.values.size(), 0);
  const GridSpec index_grid{0, 0, 1, out.cols, out.rows};
  const GridLattice local(index_grid, kLatticeStep, [&](double c, double r) {
    return frame.forward(out.lat0_deg - r * out.dlat_deg, out.lon0_deg + c * out.dlon_deg);
  });
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      const auto en = local.at(c, r);
      const std::size_t k = std::size_t(r) * out.cols + c;
      out.values[k] = float(risk.bilinear(en.x(), en.y()));
      const long gc = std::lround(grid.col_of(en.x())), gr = std::lround(grid.row_of(en.y()));
      if (gc >= 0 && gr >= 0 && gc < grid.cols && gr < grid.rows)
        out.flags[k] = defaulted[std::size_t(gr) * grid.cols + std::size_t(gc)];
    }
  return out;
}

}  // namespace vigil::maps
