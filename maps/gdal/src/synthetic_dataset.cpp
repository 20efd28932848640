#include "vigil/maps/synthetic_dataset.hpp"

#include <ogr_spatialref.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "vigil/maps/dem_loader.hpp"
#include "vigil/maps/raster_io.hpp"

namespace vigil::maps {

namespace {

std::string sibling(const std::string& dem_path, const std::string& extension) {
  std::filesystem::path p(dem_path);
  p.replace_extension(extension);
  return p.string();
}

// GeoJSON (RFC 7946, lon/lat) of features given in metres from the grid centre.
class GeoJsonWriter {
 public:
  explicit GeoJsonWriter(OGRCoordinateTransformation* to_geo) : to_geo_(to_geo) {}
  std::string position(const Eigen::Vector2d& m) const {
    double x = kSyntheticCentreEasting + m.x(), y = kSyntheticCentreNorthing + m.y();
    to_geo_->Transform(1, &x, &y);
    char text[64];
    std::snprintf(text, sizeof text, "[%.7f, %.7f]", x, y);
    return text;
  }
  std::string positions(const std::vector<Eigen::Vector2d>& ms, bool close) const {
    std::string s = "[";
    for (std::size_t k = 0; k < ms.size(); ++k)
      s += (k ? ", " : "") + position(ms[k]);
    if (close && !ms.empty()) s += ", " + position(ms.front());
    return s + "]";
  }
  static void write(const std::string& path, const std::vector<std::string>& geometries) {
    std::ofstream f(path);
    f << "{\"type\": \"FeatureCollection\", \"name\": \"synthetic sample, not real data\", "
         "\"features\": [\n";
    for (std::size_t k = 0; k < geometries.size(); ++k)
      f << (k ? ",\n" : "") << "  {\"type\": \"Feature\", \"properties\": {\"id\": " << k
        << "}, \"geometry\": " << geometries[k] << "}";
    f << "\n]}\n";
    if (!f) throw InputError(path + ": cannot write");
  }

 private:
  OGRCoordinateTransformation* to_geo_;
};

}  // namespace

SyntheticDatasetFiles write_synthetic_terrain(const SyntheticTerrain& t,
                                              const std::string& dem_path) {
  const auto& s = t.spec;
  const double half_w = (s.cols - 1) * s.spacing_m / 2, half_h = (s.rows - 1) * s.spacing_m / 2;
  // GDAL geotransforms address pixel corners; post (0, 0) is the centre of the top-left pixel.
  Georeference where{{kSyntheticCentreEasting - half_w - s.spacing_m / 2, s.spacing_m, 0.0,
                      kSyntheticCentreNorthing + half_h + s.spacing_m / 2, 0.0, -s.spacing_m},
                     kSyntheticEpsg};
  SyntheticDatasetFiles files;
  files.dem_path = dem_path;
  files.water_path = sibling(dem_path, ".water.tif");
  files.fuel_path = sibling(dem_path, ".fuel.tif");
  files.roads_path = sibling(dem_path, ".roads.geojson");
  files.settlements_path = sibling(dem_path, ".settlements.geojson");
  files.fires_path = sibling(dem_path, ".fires.geojson");
  write_float_geotiff(files.dem_path, t.heights_m, s.cols, s.rows, where);
  write_byte_geotiff(files.water_path, t.water, s.cols, s.rows, where);
  write_byte_geotiff(files.fuel_path, t.fuel, s.cols, s.rows, where);

  OGRSpatialReference utm, wgs84;
  utm.importFromEPSG(kSyntheticEpsg);
  wgs84.SetWellKnownGeogCS("WGS84");
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> to_geo(
      OGRCreateCoordinateTransformation(&utm, &wgs84));
  double x = kSyntheticCentreEasting + t.layout.mast_hill_east_m;
  double y = kSyntheticCentreNorthing + t.layout.mast_hill_north_m;
  if (!to_geo || !to_geo->Transform(1, &x, &y))
    throw InputError(dem_path + ": cannot place the mast (PROJ)");
  files.mast_lon_deg = x;
  files.mast_lat_deg = y;

  const GeoJsonWriter json(to_geo.get());
  std::vector<std::string> roads, fires;
  for (const auto& road : t.roads)
    roads.push_back("{\"type\": \"LineString\", \"coordinates\": " + json.positions(road, false) +
                    "}");
  for (const auto& fire : t.past_fires)
    fires.push_back("{\"type\": \"Point\", \"coordinates\": " + json.position(fire) + "}");
  GeoJsonWriter::write(files.roads_path, roads);
  GeoJsonWriter::write(files.settlements_path, {"{\"type\": \"Polygon\", \"coordinates\": [" +
                                                json.positions(t.town_outline, true) + "]}"});
  GeoJsonWriter::write(files.fires_path, fires);
  return files;
}

}  // namespace vigil::maps
