#pragma once
// Host only: writing rasters through GDAL.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vigil::maps {

struct Georeference {
  std::array<double, 6>
      geotransform{};  // GDAL's: origin x, pixel width, 0, origin y, 0, -pixel height
  int epsg = 0;
};

// Float32 GeoTIFF (DEFLATE, tiled), NaN as no-data; georeferenced when `where` is given.
// Throws InputError naming the file on failure.
void write_float_geotiff(const std::string& path, const std::vector<float>& values, int width,
                         int height, const std::optional<Georeference>& where);
void write_double_geotiff(const std::string& path, const std::vector<double>& values, int width,
                          int height, const std::optional<Georeference>& where);
void write_byte_geotiff(const std::string& path, const std::vector<std::uint8_t>& values, int width,
                        int height, const std::optional<Georeference>& where);
// 8-bit greyscale PNG.
void write_grey_png(const std::string& path, const std::vector<std::uint8_t>& values, int width,
                    int height);

}  // namespace vigil::maps
