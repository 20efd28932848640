#include "vigil/storage/layer_codec.hpp"

#include <zstd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include "vigil/storage/sqlite.hpp"

namespace vigil::storage {
namespace {

constexpr std::uint32_t kMagic = 0x314C4756;  // "VGL1" little-endian
enum class ValueType : std::uint8_t { u8 = 0, f32 = 1, f64 = 2 };

// Fixed little-endian header in front of the zstd frame (aarch64 and x86-64 are little-endian).
struct Header {
  std::uint32_t magic;
  std::uint8_t value_type;
  std::uint8_t quantization;
  std::uint8_t planes;    // bytes per residual, 1..4
  std::uint8_t has_mask;  // validity bitmap present
  std::int32_t width, height;
  double step;
  std::uint64_t raw_size;           // bytes of the decompressed payload
  std::int32_t code_min, code_max;  // range of the valid pixels' codes (sizes the log table)
};
static_assert(sizeof(Header) == 40);

std::uint32_t zigzag(std::int64_t v) {
  return std::uint32_t((v << 1) ^ (v >> 63));
}
std::int64_t unzigzag(std::uint32_t v) {
  return std::int64_t(v >> 1) ^ -std::int64_t(v & 1);
}

// The residual predictor shared by encoder and decoder: the left neighbour, or for the first
// pixel of a row the first pixel of the row above. Loops run row by row: no division per pixel.
template <typename Visit>
void for_each_predicted(int width, int height, Visit&& visit) {
  std::int64_t row_first = 0;
  std::size_t i = 0;
  for (int r = 0; r < height; ++r) {
    std::int64_t previous = row_first;
    for (int c = 0; c < width; ++c, ++i) {
      previous = visit(i, previous);  // returns the pixel's code
      if (c == 0) row_first = previous;
    }
  }
}

template <typename T>
std::int64_t quantize(T v, const Encoding& e) {
  double code = double(v);
  if (e.quantization == Quantization::linear) code = std::nearbyint(double(v) / e.step);
  if (e.quantization == Quantization::log) {
    if (!(v > 0)) throw StorageError("a log-quantised layer holds a value <= 0");
    code = std::nearbyint(std::log(double(v)) / e.step);
  }
  if (!(std::abs(code) < 1.0e9)) throw StorageError("a layer value is beyond its encoding's range");
  return std::int64_t(code);
}

[[noreturn]] void corrupt(const std::string& name, const std::string& why) {
  throw StorageError("layer '" + name + "' is corrupt: " + why);
}

template <typename T>
std::vector<std::uint8_t> encode_values(const std::vector<T>& values, const Layer& layer,
                                        ValueType type, int zstd_level) {
  const std::size_t n = values.size();
  if (n > (std::size_t(1) << 28)) throw StorageError("layer '" + layer.name + "' is too large");
  if (n != std::size_t(layer.width_px) * std::size_t(layer.height_px) || layer.width_px <= 0)
    throw StorageError("layer '" + layer.name + "' has " + std::to_string(n) + " values for " +
                       std::to_string(layer.width_px) + "x" + std::to_string(layer.height_px) +
                       " pixels");
  // Per-thread scratch that keeps its pages between layers (first-touch page faults cost more
  // than the encoding itself on small machines).
  thread_local std::vector<std::uint8_t> mask;
  thread_local std::vector<std::uint32_t> residuals;
  thread_local std::vector<std::uint8_t> payload;
  mask.assign((n + 7) / 8, 0);
  residuals.resize(n);
  bool any_invalid = false;
  std::uint32_t largest = 0;
  std::int64_t code_min = 0, code_max = 0;
  bool any_valid = false;
  for_each_predicted(layer.width_px, layer.height_px, [&](std::size_t i, std::int64_t prediction) {
    std::int64_t code = prediction;  // an invalid pixel repeats the prediction: residual 0
    if (std::isfinite(double(values[i]))) {
      mask[i / 8] |= std::uint8_t(1u << (i % 8));
      code = quantize(values[i], layer.encoding);
      code_min = any_valid ? std::min(code_min, code) : code;
      code_max = any_valid ? std::max(code_max, code) : code;
      any_valid = true;
    } else {
      any_invalid = true;
    }
    residuals[i] = zigzag(code - prediction);
    largest = std::max(largest, residuals[i]);
    return code;
  });
  const int planes = largest < (1u << 8)    ? 1
                     : largest < (1u << 16) ? 2
                     : largest < (1u << 24) ? 3
                                            : 4;

  payload.resize(n * std::size_t(planes) + (any_invalid ? mask.size() : 0));
  std::uint8_t* out = payload.data();
  if (any_invalid) out = std::copy(mask.begin(), mask.end(), out);
  for (int p = 0; p < planes; ++p)
    for (std::size_t i = 0; i < n; ++i)
      *out++ = std::uint8_t(residuals[i] >> (8 * p));

  Header h{kMagic,
           std::uint8_t(type),
           std::uint8_t(layer.encoding.quantization),
           std::uint8_t(planes),
           std::uint8_t(any_invalid),
           layer.width_px,
           layer.height_px,
           layer.encoding.step,
           payload.size(),
           std::int32_t(code_min),
           std::int32_t(code_max)};
  const std::size_t bound = ZSTD_compressBound(payload.size());
  if (ZSTD_isError(bound) || bound > (std::size_t(1) << 40))
    throw StorageError("layer too large to compress");
  thread_local std::vector<std::uint8_t> packed_scratch;
  packed_scratch.resize(bound);
  // One compression context per thread: ZSTD_compress would allocate and clear a new one per call.
  thread_local std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> context(ZSTD_createCCtx(),
                                                                            &ZSTD_freeCCtx);
  const std::size_t packed =
      ZSTD_compressCCtx(context.get(), packed_scratch.data(), packed_scratch.size(), payload.data(),
                        payload.size(), zstd_level);
  if (ZSTD_isError(packed)) throw StorageError(std::string("zstd: ") + ZSTD_getErrorName(packed));
  std::vector<std::uint8_t> blob(sizeof(Header) + packed);
  std::memcpy(blob.data(), &h, sizeof(Header));
  std::memcpy(blob.data() + sizeof(Header), packed_scratch.data(), packed);
  return blob;
}

// Dequantisation through a table of every code the layer uses when that range is small: one
// exp() per distinct code instead of one per pixel.
template <typename T>
class Dequantizer {
 public:
  Dequantizer(const Header& h, std::int64_t lo, std::int64_t hi) : h_(h), lo_(lo) {
    if (h.quantization == std::uint8_t(Quantization::log) && hi >= lo && hi - lo < (1 << 22)) {
      // exp(c step) by repeated multiplication, re-anchored on an exact exp() every 1024 codes:
      // the drift stays below 1e-12, far under float precision.
      table_.resize(std::size_t(hi - lo + 1));
      const double ratio = std::exp(h.step);
      double value = 0.0;
      for (std::int64_t c = lo; c <= hi; ++c) {
        value = ((c - lo) % 1024 == 0) ? std::exp(double(c) * h.step) : value * ratio;
        table_[std::size_t(c - lo)] = T(value);
      }
    }
  }
  T operator()(std::int64_t code) const {
    return table_.empty() ? compute(code) : table_[std::size_t(code - lo_)];
  }

 private:
  T compute(std::int64_t code) const {
    switch (Quantization(h_.quantization)) {
      case Quantization::linear:
        return T(double(code) * h_.step);
      case Quantization::log:
        return T(std::exp(double(code) * h_.step));
      case Quantization::exact_u8:
        break;
    }
    return T(code);
  }
  Header h_;
  std::int64_t lo_;
  std::vector<T> table_;
};

// Decodes straight into `values`, reusing its capacity, in one pass with no per-pixel
// temporaries (their page faults would cost more than the decoding). Every code must lie in the
// header's range, or the blob is corrupt.
template <typename T, int kPlanes>
void decode_values(const std::string& name, const Header& h,
                   const std::vector<std::uint8_t>& payload, std::vector<T>& values) {
  const std::size_t n = std::size_t(h.width) * std::size_t(h.height);
  const std::size_t mask_bytes = h.has_mask ? (n + 7) / 8 : 0;
  if (payload.size() != mask_bytes + n * kPlanes)
    corrupt(name, "payload size does not match its header");
  const std::uint8_t* mask = payload.data();
  const std::uint8_t* planes = payload.data() + mask_bytes;
  auto residual = [planes, n](std::size_t i) {
    std::uint32_t r = planes[i];
    for (int p = 1; p < kPlanes; ++p)
      r |= std::uint32_t(planes[std::size_t(p) * n + i]) << (8 * p);
    return unzigzag(r);
  };
  const std::int64_t lo = h.code_min, hi = h.code_max;
  bool out_of_range = false;
  values.resize(n);
  const Dequantizer<T> dequantize(h, lo, hi);
  for_each_predicted(h.width, h.height, [&](std::size_t i, std::int64_t prediction) {
    const std::int64_t code = prediction + residual(i);
    if constexpr (std::is_floating_point_v<T>) {
      const bool valid = !h.has_mask || (mask[i / 8] >> (i % 8)) & 1u;
      out_of_range |= valid && (code < lo || code > hi);
      values[i] = valid && !out_of_range ? dequantize(code) : std::numeric_limits<T>::quiet_NaN();
    } else {
      out_of_range |= code < lo || code > hi;
      values[i] = out_of_range ? T(0) : dequantize(code);
    }
    return code;
  });
  if (out_of_range) corrupt(name, "a residual leaves the encoding's range");
}

template <typename T>
void decode_values(const std::string& name, const Header& h,
                   const std::vector<std::uint8_t>& payload, std::vector<T>& values) {
  switch (h.planes) {
    case 1:
      return decode_values<T, 1>(name, h, payload, values);
    case 2:
      return decode_values<T, 2>(name, h, payload, values);
    case 3:
      return decode_values<T, 3>(name, h, payload, values);
    default:
      return decode_values<T, 4>(name, h, payload, values);
  }
}

template <typename T>
void decode_into(const std::string& name, const Header& h, const std::vector<std::uint8_t>& payload,
                 LayerValues& values) {
  if (!std::holds_alternative<std::vector<T>>(values)) values = std::vector<T>();
  decode_values(name, h, payload, std::get<std::vector<T>>(values));
}

}  // namespace

std::string Encoding::describe() const {
  std::ostringstream s;
  switch (quantization) {
    case Quantization::exact_u8:
      return "u8";
    case Quantization::linear:
      s << "linear:" << step;
      break;
    case Quantization::log:
      s << "log:" << step;
      break;
  }
  return s.str();
}

std::vector<std::uint8_t> encode_layer(const Layer& layer, int zstd_level) {
  if (layer.encoding.quantization != Quantization::exact_u8 && !(layer.encoding.step > 0.0))
    throw StorageError("layer '" + layer.name + "': quantisation step must be positive");
  return std::visit(
      [&](const auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        const ValueType type = std::is_same_v<T, std::uint8_t> ? ValueType::u8
                               : std::is_same_v<T, float>      ? ValueType::f32
                                                               : ValueType::f64;
        if (type == ValueType::u8 && layer.encoding.quantization != Quantization::exact_u8)
          throw StorageError("layer '" + layer.name + "': 8-bit values take the exact encoding");
        return encode_values(v, layer, type, zstd_level);
      },
      layer.values);
}

Layer decode_layer(const std::string& name, const std::vector<std::uint8_t>& blob) {
  return decode_layer(name, blob.data(), blob.size());
}

Layer decode_layer(const std::string& name, const std::uint8_t* data, std::size_t size) {
  Layer layer;
  decode_layer_into(name, data, size, layer);
  return layer;
}

void decode_layer_into(const std::string& name, const std::uint8_t* data, std::size_t size,
                       Layer& layer) {
  Header h;
  if (size < sizeof(Header)) corrupt(name, "shorter than its header");
  std::memcpy(&h, data, sizeof(Header));
  if (h.magic != kMagic) corrupt(name, "not a Vigil layer (bad magic)");
  if (h.value_type > 2 || h.quantization > 2 || h.planes < 1 || h.planes > 4 || h.width <= 0 ||
      h.height <= 0 || std::int64_t(h.width) * h.height > (std::int64_t(1) << 28))
    corrupt(name, "header out of range");
  const std::size_t n = std::size_t(h.width) * std::size_t(h.height);
  if (h.raw_size != (h.has_mask ? (n + 7) / 8 : 0) + n * h.planes)
    corrupt(name, "payload size mismatch");
  // The decompressed payload lives in a per-thread scratch buffer that keeps its pages.
  thread_local std::vector<std::uint8_t> payload;
  thread_local std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> dcontext(ZSTD_createDCtx(),
                                                                             &ZSTD_freeDCtx);
  payload.resize(h.raw_size);
  const std::size_t got = ZSTD_decompressDCtx(dcontext.get(), payload.data(), payload.size(),
                                              data + sizeof(Header), size - sizeof(Header));
  if (ZSTD_isError(got) || got != payload.size()) corrupt(name, "compressed data does not decode");

  // Decode fully before touching `layer`, so that a corrupt blob leaves it as it was.
  Layer decoded{
      name, h.width, h.height, std::move(layer.values), {Quantization(h.quantization), h.step}};
  try {
    switch (ValueType(h.value_type)) {
      case ValueType::u8:
        decode_into<std::uint8_t>(name, h, payload, decoded.values);
        break;
      case ValueType::f32:
        decode_into<float>(name, h, payload, decoded.values);
        break;
      case ValueType::f64:
        decode_into<double>(name, h, payload, decoded.values);
        break;
    }
  } catch (...) {
    layer.values = std::move(decoded.values);
    throw;
  }
  layer = std::move(decoded);
}

}  // namespace vigil::storage
