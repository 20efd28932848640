#include "vigil/maps/raster_io.hpp"

#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <memory>

#include "vigil/maps/dem_loader.hpp"

namespace vigil::maps {
namespace {

struct Closer {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, Closer>;

void fail(const std::string& path, const std::string& what) {
  const char* reason = CPLGetLastErrorMsg();
  throw InputError(path + ": " + what + ((reason && *reason) ? std::string(": ") + reason : ""));
}

void georeference(GDALDataset& d, const std::string& path,
                  const std::optional<Georeference>& where) {
  if (!where) return;
  double gt[6];
  for (int i = 0; i < 6; ++i)
    gt[i] = where->geotransform[std::size_t(i)];
  d.SetGeoTransform(gt);
  OGRSpatialReference srs;
  if (srs.importFromEPSG(where->epsg) != OGRERR_NONE) fail(path, "unknown EPSG code");
  d.SetSpatialRef(&srs);
}

template <typename T>
void write_geotiff(const std::string& path, const std::vector<T>& values, int width, int height,
                   GDALDataType type, const std::optional<Georeference>& where,
                   std::optional<double> nodata) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  CPLStringList options;
  options.SetNameValue("COMPRESS", "DEFLATE");
  options.SetNameValue("TILED", "YES");
  options.SetNameValue("PREDICTOR", type == GDT_Byte ? "2" : "3");
  CPLErrorReset();
  DatasetPtr d(driver->Create(path.c_str(), width, height, 1, type, options.List()));
  if (!d) fail(path, "cannot create GeoTIFF");
  georeference(*d, path, where);
  GDALRasterBand* band = d->GetRasterBand(1);
  if (nodata) band->SetNoDataValue(*nodata);
  if (band->RasterIO(GF_Write, 0, 0, width, height, const_cast<T*>(values.data()), width, height,
                     type, 0, 0) != CE_None)
    fail(path, "cannot write pixels");
  d.reset();
}

}  // namespace

void write_float_geotiff(const std::string& path, const std::vector<float>& values, int width,
                         int height, const std::optional<Georeference>& where) {
  write_geotiff(path, values, width, height, GDT_Float32, where, std::nan(""));
}

void write_double_geotiff(const std::string& path, const std::vector<double>& values, int width,
                          int height, const std::optional<Georeference>& where) {
  write_geotiff(path, values, width, height, GDT_Float64, where, std::nan(""));
}

void write_byte_geotiff(const std::string& path, const std::vector<std::uint8_t>& values, int width,
                        int height, const std::optional<Georeference>& where) {
  write_geotiff(path, values, width, height, GDT_Byte, where, std::nullopt);
}

void write_grey_png(const std::string& path, const std::vector<std::uint8_t>& values, int width,
                    int height) {
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* png = GetGDALDriverManager()->GetDriverByName("PNG");
  DatasetPtr d(mem->Create("", width, height, 1, GDT_Byte, nullptr));
  if (d->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, width, height,
                                    const_cast<std::uint8_t*>(values.data()), width, height,
                                    GDT_Byte, 0, 0) != CE_None)
    fail(path, "cannot fill image");
  CPLErrorReset();
  DatasetPtr out(png->CreateCopy(path.c_str(), d.get(), FALSE, nullptr, nullptr, nullptr));
  if (!out) fail(path, "cannot write PNG");
}

}  // namespace vigil::maps
