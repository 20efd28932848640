#pragma once
// Small georeferenced rasters written by tests, through GDAL.

#include <functional>
#include <string>

namespace vigil::test {

// Writes a Float32 GeoTIFF of cols x rows posts in EPSG `epsg`, post (0, 0) at the top-left
// centre (x0, y0), spacing `step` (y decreasing downwards), heights from f(x, y); `nodata`
// marks posts where f returns NaN.
void write_test_raster(const std::string& path, int epsg, double x0, double y0, double step,
                       int cols, int rows, const std::function<double(double x, double y)>& f);

}  // namespace vigil::test
