// Layer compression: lossless where exact, within the stated quantisation error elsewhere,
// NaN kept, corruption detected.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "vigil/storage/layer_codec.hpp"
#include "vigil/storage/sqlite.hpp"

using namespace vigil::storage;

namespace {
constexpr int kW = 173, kH = 91;

template <typename T>
std::vector<T> smooth_field(double scale, double offset, bool with_nan) {
  std::vector<T> v(std::size_t(kW) * kH);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-1, 1);
  for (int r = 0; r < kH; ++r)
    for (int c = 0; c < kW; ++c) {
      const std::size_t i = std::size_t(r) * kW + c;
      v[i] =
          T(offset + scale * (std::sin(c / 17.0) * std::cos(r / 9.0) + 1.01 + 0.01 * noise(rng)));
      if (with_nan && r < 20 && c > r) v[i] = std::numeric_limits<T>::quiet_NaN();
    }
  return v;
}

template <typename T>
const std::vector<T>& values_of(const Layer& l) {
  return std::get<std::vector<T>>(l.values);
}
}  // namespace

TEST_CASE("8-bit classes round-trip exactly", "[codec]") {
  std::vector<std::uint8_t> classes(std::size_t(kW) * kH);
  for (std::size_t i = 0; i < classes.size(); ++i)
    classes[i] = std::uint8_t((i / 37) % 4);
  const Layer in{"class", kW, kH, classes, Encoding::exact()};
  const Layer out = decode_layer("class", encode_layer(in));
  CHECK(values_of<std::uint8_t>(out) == classes);
  CHECK(out.width_px == kW);
  CHECK(out.height_px == kH);
}

TEST_CASE("linear quantisation stays within half a step, NaN survives", "[codec]") {
  const auto elevation = smooth_field<float>(1500.0, 300.0, true);
  const Layer out =
      decode_layer("e", encode_layer({"e", kW, kH, elevation, Encoding::linear_step(0.01)}));
  const auto& back = values_of<float>(out);
  int nan = 0;
  for (std::size_t i = 0; i < elevation.size(); ++i) {
    if (std::isnan(elevation[i])) {
      REQUIRE(std::isnan(back[i]));
      ++nan;
    } else {
      REQUIRE(std::abs(double(back[i]) - double(elevation[i])) <=
              0.005 + 1e-4);  // + float rounding
    }
  }
  CHECK(nan > 100);
}

TEST_CASE("log quantisation stays within half a relative step", "[codec]") {
  const auto distance = smooth_field<float>(20000.0, 50.0, true);
  const double step = 2e-5;
  const Layer out =
      decode_layer("d", encode_layer({"d", kW, kH, distance, Encoding::log_step(step)}));
  const auto& back = values_of<float>(out);
  for (std::size_t i = 0; i < distance.size(); ++i) {
    if (std::isnan(distance[i])) continue;
    REQUIRE(std::abs(double(back[i]) / double(distance[i]) - 1.0) <= step / 2 + 1e-7);
  }
}

TEST_CASE("double layers keep 1e-7 degree steps", "[codec]") {
  const auto lat = smooth_field<double>(0.3, 47.2, true);
  const Layer out =
      decode_layer("lat", encode_layer({"lat", kW, kH, lat, Encoding::linear_step(1e-7)}));
  const auto& back = values_of<double>(out);
  for (std::size_t i = 0; i < lat.size(); ++i)
    if (!std::isnan(lat[i])) REQUIRE(std::abs(back[i] - lat[i]) <= 0.5e-7 + 1e-12);
}

TEST_CASE("smooth layers compress well", "[codec]") {
  const auto distance = smooth_field<float>(20000.0, 50.0, false);
  const auto blob = encode_layer({"d", kW, kH, distance, Encoding::log_step(2e-5)});
  CHECK(blob.size() < distance.size() * sizeof(float) / 2);
}

TEST_CASE("values an encoding cannot hold are refused", "[codec]") {
  std::vector<float> v(std::size_t(kW) * kH, 1.0f);
  v[5] = -2.0f;
  CHECK_THROWS_AS(encode_layer({"d", kW, kH, v, Encoding::log_step(1e-4)}), StorageError);
  v[5] = 1e30f;
  CHECK_THROWS_AS(encode_layer({"d", kW, kH, v, Encoding::linear_step(0.01)}), StorageError);
  CHECK_THROWS_AS(encode_layer({"d", kW + 1, kH, std::vector<float>(10), Encoding::linear_step(1)}),
                  StorageError);
}

TEST_CASE("corrupt blobs are rejected whole", "[codec]") {
  const auto elevation = smooth_field<float>(1500.0, 300.0, true);
  const auto blob = encode_layer({"e", kW, kH, elevation, Encoding::linear_step(0.01)});
  auto truncated = blob;
  truncated.resize(blob.size() - 9);
  CHECK_THROWS_WITH(decode_layer("e", truncated), Catch::Contains("corrupt"));
  auto bad_magic = blob;
  bad_magic[0] ^= 0xff;
  CHECK_THROWS_WITH(decode_layer("e", bad_magic), Catch::Contains("bad magic"));
  auto bad_size = blob;
  bad_size[8] ^= 0x10;  // width
  CHECK_THROWS_WITH(decode_layer("e", bad_size), Catch::Contains("corrupt"));
  CHECK_THROWS_AS(decode_layer("e", std::vector<std::uint8_t>(5)), StorageError);
}
