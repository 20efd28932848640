#include "vigil/maps/synthetic_dataset.hpp"

#include <ogr_spatialref.h>

#include <filesystem>

#include "vigil/maps/dem_loader.hpp"
#include "vigil/maps/raster_io.hpp"

namespace vigil::maps {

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
  std::filesystem::path water(dem_path);
  water.replace_extension(".water.tif");
  files.water_path = water.string();
  write_float_geotiff(files.dem_path, t.heights_m, s.cols, s.rows, where);
  write_byte_geotiff(files.water_path, t.water, s.cols, s.rows, where);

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
  return files;
}

}  // namespace vigil::maps
