#include "raster_sampler.hpp"

#include <cpl_conv.h>
#include <cpl_error.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vigil/maps/dem_loader.hpp"

namespace vigil::maps::detail {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string last_gdal_error() {
  const char* message = CPLGetLastErrorMsg();
  return (message && *message) ? message : "GDAL gave no reason";
}
}  // namespace

RasterSampler::RasterSampler(const std::string& path) : path_(path) {
  GDALAllRegister();
  CPLErrorReset();
  CPLPushErrorHandler(CPLQuietErrorHandler);
  dataset_.reset(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  CPLPopErrorHandler();
  if (!dataset_) throw InputError(path + ": cannot read as a raster: " + last_gdal_error());
  if (dataset_->GetRasterCount() < 1) throw InputError(path + ": raster has no band");
  band_ = dataset_->GetRasterBand(1);
  width_ = dataset_->GetRasterXSize();
  height_ = dataset_->GetRasterYSize();
  if (dataset_->GetGeoTransform(geo_) != CE_None || !GDALInvGeoTransform(geo_, inverse_geo_))
    throw InputError(path + ": raster has no usable geotransform (not georeferenced)");
  const OGRSpatialReference* srs = dataset_->GetSpatialRef();
  if (!srs || srs->IsEmpty())
    throw InputError(path + ": raster has no coordinate reference system");
  OGRSpatialReference raster_srs(*srs), wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  raster_srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  to_raster_.reset(OGRCreateCoordinateTransformation(&wgs84, &raster_srs));
  to_wgs84_.reset(OGRCreateCoordinateTransformation(&raster_srs, &wgs84));
  if (!to_raster_ || !to_wgs84_)
    throw InputError(path +
                     ": no transformation from WGS84 to the raster's CRS: " + last_gdal_error());
  int has = 0;
  nodata_ = band_->GetNoDataValue(&has);
  has_nodata_ = has != 0;
}

Eigen::Vector2d RasterSampler::pixel_of(double lat_deg, double lon_deg) const {
  double x = lon_deg, y = lat_deg;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const bool ok = to_raster_->Transform(1, &x, &y);
  CPLPopErrorHandler();
  if (!ok) return {kNaN, kNaN};
  double px, py;
  GDALApplyGeoTransform(const_cast<double*>(inverse_geo_), x, y, &px, &py);
  return {px - 0.5, py - 0.5};  // GDAL's pixel corners to pixel centres
}

Eigen::Vector2d RasterSampler::geodetic_of(double px, double py) const {
  double x, y;
  GDALApplyGeoTransform(const_cast<double*>(geo_), px + 0.5, py + 0.5, &x, &y);
  if (!to_wgs84_->Transform(1, &x, &y)) return {kNaN, kNaN};
  return {y, x};
}

void RasterSampler::load_window(int x0, int y0, int x1, int y1) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_ - 1);
  y1 = std::min(y1, height_ - 1);
  win_x0_ = x0;
  win_y0_ = y0;
  win_w_ = std::max(0, x1 - x0 + 1);
  win_h_ = std::max(0, y1 - y0 + 1);
  window_.assign(std::size_t(win_w_) * win_h_, 0.0f);
  if (window_.empty()) return;
  CPLErrorReset();
  if (band_->RasterIO(GF_Read, x0, y0, win_w_, win_h_, window_.data(), win_w_, win_h_, GDT_Float32,
                      0, 0) != CE_None)
    throw InputError(path_ + ": cannot read pixels: " + last_gdal_error());
  for (float& v : window_)
    if ((has_nodata_ && double(v) == double(float(nodata_))) || !std::isfinite(v)) v = float(kNaN);
}

double RasterSampler::window_value(int x, int y) const {
  const int wx = x - win_x0_, wy = y - win_y0_;
  if (wx < 0 || wy < 0 || wx >= win_w_ || wy >= win_h_) return kNaN;
  return window_[std::size_t(wy) * win_w_ + wx];
}

double RasterSampler::bilinear(double px, double py) const {
  if (!(std::isfinite(px) && std::isfinite(py))) return kNaN;
  const double fx = std::floor(px), fy = std::floor(py);
  const int x = int(fx), y = int(fy);
  const double a = px - fx, b = py - fy;
  const double v00 = window_value(x, y), v10 = window_value(x + 1, y);
  const double v01 = window_value(x, y + 1), v11 = window_value(x + 1, y + 1);
  // On an exact post (the far edge of the raster) the neighbours beyond it do not matter.
  const double top = a == 0.0 ? v00 : v00 * (1 - a) + v10 * a;
  const double bottom = a == 0.0 ? v01 : v01 * (1 - a) + v11 * a;
  return b == 0.0 ? top : top * (1 - b) + bottom * b;
}

double RasterSampler::nearest(double px, double py) const {
  if (!(std::isfinite(px) && std::isfinite(py))) return kNaN;
  return window_value(int(std::lround(px)), int(std::lround(py)));
}

}  // namespace vigil::maps::detail
