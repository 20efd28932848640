#pragma once
// The paper's three methods (§6), standard and adaptive (§5), behind the Detector interface.
// One detector per camera preset: built from a method config and the preset's maps.

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vigil/detect/detector.hpp"
#include "vigil/detect/params.hpp"
#include "vigil/detect/stabiliser.hpp"

namespace vigil::detect {

enum class Method { m1, m2, m3 };
enum class Variant { standard, adaptive };

const char* to_string(Method m);
const char* to_string(Variant v);
// Throw std::invalid_argument naming the accepted values.
Method parse_method(const std::string& name);
Variant parse_variant(const std::string& name);

// Bits of Region::stages_passed.
namespace stage {
inline constexpr std::uint32_t motion = 1u << 0;
inline constexpr std::uint32_t energy = 1u << 1;    // wavelet energy decrease (M1) / texture (M3)
inline constexpr std::uint32_t chroma = 1u << 2;    // chrominance decrease (M1) / colour (M3)
inline constexpr std::uint32_t flicker = 1u << 3;   // boundary flicker (M1, >= 8 fps)
inline constexpr std::uint32_t convex = 1u << 4;    // convexity (M1)
inline constexpr std::uint32_t vote = 1u << 5;      // M1's weighted vote
inline constexpr std::uint32_t context = 1u << 6;   // M3's sky / water / land rule
inline constexpr std::uint32_t dynamics = 1u << 7;  // M3's growth, rise, persistence
inline constexpr std::uint32_t blue = 1u << 8;      // M2's blue rise against the reference
inline constexpr std::uint32_t persistence = 1u << 9;
inline constexpr std::uint32_t bin_growth = 1u << 10;  // M2's own growth constraint
inline constexpr std::uint32_t components = 1u << 11;  // M2's limit on connected components
inline constexpr std::uint32_t min_area = 1u << 16;    // §5 adaptations
inline constexpr std::uint32_t growth = 1u << 17;
inline constexpr std::uint32_t fri = 1u << 18;
inline constexpr std::uint32_t confirmed = 1u << 19;  // passed for enough consecutive frames
}  // namespace stage

// The names of the stage:: bits set in stages, in bit order, joined by '|' ("motion|energy|fri");
// empty for none. Bits without a stage are named by their number ("bit12").
std::string stage_names(std::uint32_t stages);

struct DetectorConfig {
  Method method = Method::m3;
  Variant variant = Variant::adaptive;
  AdaptationSwitches adaptations;  // adaptive variant only
  AdaptationParams adaptation_params;
  // Base parameters of the method by name (method_parameters() lists them); the same for both
  // variants, so the comparison differs only by the adaptations.
  std::map<std::string, double> overrides;
  // Mast-shake compensation before the method, in both variants (stabiliser.hpp).
  StabiliserParams stabiliser;
};

// Throws std::invalid_argument: an adaptive detector without maps (or, with the FRI adaptation
// on, without an FRI layer) refuses to start, rather than silently running as standard;
// invalid maps (validate_maps) and unknown parameter names are rejected too.
std::unique_ptr<Detector> make_detector(const DetectorConfig& config, const SceneMaps& maps);

// A method's base parameters by name: their defaults, with `overrides` applied (throws
// std::invalid_argument on an unknown name).
std::vector<std::pair<std::string, double>> method_parameters(
    Method method, const std::map<std::string, double>& overrides = {});

}  // namespace vigil::detect
