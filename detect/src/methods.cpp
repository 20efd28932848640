#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <utility>

#include "methods_internal.hpp"

namespace vigil::detect {

const char* to_string(Method m) {
  switch (m) {
    case Method::m1:
      return "m1";
    case Method::m2:
      return "m2";
    case Method::m3:
      return "m3";
  }
  return "?";
}

const char* to_string(Variant v) {
  return v == Variant::standard ? "standard" : "adaptive";
}

std::string stage_names(std::uint32_t stages) {
  static const std::pair<std::uint32_t, const char*> kNames[] = {
      {stage::motion, "motion"},
      {stage::energy, "energy"},
      {stage::chroma, "chroma"},
      {stage::flicker, "flicker"},
      {stage::convex, "convex"},
      {stage::vote, "vote"},
      {stage::context, "context"},
      {stage::dynamics, "dynamics"},
      {stage::blue, "blue"},
      {stage::persistence, "persistence"},
      {stage::bin_growth, "bin_growth"},
      {stage::components, "components"},
      {stage::min_area, "min_area"},
      {stage::growth, "growth"},
      {stage::fri, "fri"},
      {stage::confirmed, "confirmed"}};
  std::string out;
  for (int bit = 0; bit < 32; ++bit) {
    const std::uint32_t flag = 1u << bit;
    if (!(stages & flag)) continue;
    const auto* named = std::find_if(std::begin(kNames), std::end(kNames),
                                     [&](const auto& n) { return n.first == flag; });
    if (!out.empty()) out += '|';
    out += named != std::end(kNames) ? std::string(named->second) : "bit" + std::to_string(bit);
  }
  return out;
}

Method parse_method(const std::string& name) {
  for (Method m : {Method::m1, Method::m2, Method::m3})
    if (name == to_string(m)) return m;
  throw std::invalid_argument("method must be m1, m2 or m3, not '" + name + "'");
}

Variant parse_variant(const std::string& name) {
  for (Variant v : {Variant::standard, Variant::adaptive})
    if (name == to_string(v)) return v;
  throw std::invalid_argument("variant must be standard or adaptive, not '" + name + "'");
}

std::unique_ptr<Detector> make_detector(const DetectorConfig& config, const SceneMaps& maps) {
  switch (config.method) {
    case Method::m1:
      return make_method1(config, maps);
    case Method::m2:
      return make_method2(config, maps);
    case Method::m3:
      return make_method3(config, maps);
  }
  throw std::invalid_argument("unknown method");
}

std::vector<std::pair<std::string, double>> method_parameters(
    Method method, const std::map<std::string, double>& overrides) {
  switch (method) {
    case Method::m1:
      return method1_parameters(overrides);
    case Method::m2:
      return method2_parameters(overrides);
    case Method::m3:
      return method3_parameters(overrides);
  }
  return {};
}

}  // namespace vigil::detect
