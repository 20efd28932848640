#pragma once
// Compression of one per-pixel layer: quantise to integers (only where the loss is far below
// what detection needs, see docs/STORAGE.md), predict each value from its left neighbour,
// split the residuals into byte planes, then zstd. NaN ("no ground point") is kept exactly in a
// validity bitmap.

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace vigil::storage {

enum class Quantization : std::uint8_t {
  exact_u8 = 0,  // 8-bit classes, lossless
  linear = 1,    // value = code * step; error <= step / 2
  log = 2,       // value = exp(code * step); relative error <= step / 2 (positive values only)
};

struct Encoding {
  Quantization quantization = Quantization::exact_u8;
  double step = 1.0;

  static Encoding exact() { return {Quantization::exact_u8, 1.0}; }
  static Encoding linear_step(double step) { return {Quantization::linear, step}; }
  static Encoding log_step(double relative_step) { return {Quantization::log, relative_step}; }
  std::string describe() const;
};

using LayerValues =
    std::variant<std::vector<std::uint8_t>, std::vector<float>, std::vector<double>>;

struct Layer {
  std::string name;
  int width_px = 0;
  int height_px = 0;
  LayerValues values;
  Encoding encoding;
};

// Throws StorageError on values the encoding cannot represent (a code beyond 32 bits, a
// non-positive value in a log layer).
std::vector<std::uint8_t> encode_layer(const Layer& layer, int zstd_level = 9);
// Throws StorageError on a malformed or truncated blob; never returns a partial layer.
Layer decode_layer(const std::string& name, const std::vector<std::uint8_t>& blob);
Layer decode_layer(const std::string& name, const std::uint8_t* data, std::size_t size);
// The same, reusing the memory of `layer`'s values (a mast switching presets decodes into the
// buffers it already has). On error `layer` keeps no partial values of the new blob.
void decode_layer_into(const std::string& name, const std::uint8_t* data, std::size_t size,
                       Layer& layer);

}  // namespace vigil::storage
