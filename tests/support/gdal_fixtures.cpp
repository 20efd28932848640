#include "gdal_fixtures.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace vigil::test {

void write_test_raster(const std::string& path, int epsg, double x0, double y0, double step,
                       int cols, int rows, const std::function<double(double, double)>& f) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* d = driver->Create(path.c_str(), cols, rows, 1, GDT_Float32, nullptr);
  if (!d) throw std::runtime_error("cannot create " + path);
  double gt[6] = {x0 - step / 2, step, 0, y0 + step / 2, 0, -step};
  d->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  d->SetSpatialRef(&srs);
  std::vector<float> values(std::size_t(cols) * rows);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double v = f(x0 + c * step, y0 - r * step);
      values[std::size_t(r) * cols + c] = std::isnan(v) ? -9999.0f : float(v);
    }
  d->GetRasterBand(1)->SetNoDataValue(-9999.0);
  if (d->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, cols, rows, values.data(), cols, rows,
                                    GDT_Float32, 0, 0) != CE_None)
    throw std::runtime_error("cannot write " + path);
  GDALClose(d);
}

}  // namespace vigil::test
