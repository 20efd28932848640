#pragma once
// One band of a GDAL raster, mapped from WGS84 and read into memory over a window.

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace vigil::maps::detail {

class RasterSampler {
 public:
  // Throws InputError naming the file when it cannot be opened or has no usable georeferencing.
  explicit RasterSampler(const std::string& path);

  const std::string& path() const { return path_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Continuous pixel-centre coordinates: (0, 0) is the centre of the top-left pixel. NaN when
  // the point cannot be transformed into the raster's CRS.
  Eigen::Vector2d pixel_of(double lat_deg, double lon_deg) const;
  Eigen::Vector2d geodetic_of(double px, double py) const;  // (lat, lon) of a pixel centre
  // Reads the pixels [x0, x1] x [y0, y1] (clipped to the raster) into memory.
  void load_window(int x0, int y0, int x1, int y1);
  // Bilinear value in the loaded window; NaN outside it or next to no-data.
  double bilinear(double px, double py) const;
  double nearest(double px, double py) const;

 private:
  double window_value(int x, int y) const;

  std::string path_;
  struct Closer {
    void operator()(GDALDataset* d) const { GDALClose(d); }
  };
  std::unique_ptr<GDALDataset, Closer> dataset_;
  GDALRasterBand* band_ = nullptr;
  int width_ = 0, height_ = 0;
  double geo_[6] = {}, inverse_geo_[6] = {};
  std::unique_ptr<OGRCoordinateTransformation> to_raster_, to_wgs84_;
  bool has_nodata_ = false;
  double nodata_ = 0.0;
  int win_x0_ = 0, win_y0_ = 0, win_w_ = 0, win_h_ = 0;
  std::vector<float> window_;
};

}  // namespace vigil::maps::detail
