#pragma once
// The micro-location fire risk index (paper §4.2, ALGORITHMS.md F): per ground cell, hazard
// scores in [0, 1] from fuel, terrain and human layers and fire history, combined by weights
// into a static index; a weather factor from the day's FWI scales it. Pure: grids in, grids out.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vigil/maps/height_field.hpp"
#include "vigil/maps/preset_maps.hpp"

namespace vigil::maps {

// Linear from (x0, s0) to (x1, s1), constant outside.
struct Ramp {
  double x0, s0, x1, s1;
  double operator()(double x) const;
};

// The layers of the index, in the order of the bits of `defaulted` masks.
enum class RiskInput : std::uint8_t { fuel, slope, aspect, elevation, roads, settlements, history };
inline constexpr int kRiskInputs = 7;
const char* to_string(RiskInput input);

struct FireRiskModel {
  // Weights of the sub-scores; 0 leaves a layer out. Defaults: fuel dominates, as in the
  // indices the paper cites [44-48]; people and terrain next; history last (sparse data).
  double weights[kRiskInputs] = {0.35, 0.15, 0.10, 0.05, 0.15, 0.10, 0.10};
  Ramp slope_deg{0.0, 0.0, 35.0, 1.0};          // fire runs uphill faster
  Ramp elevation_m{0.0, 1.0, 2000.0, 0.2};      // lower is drier in the Mediterranean summer
  Ramp road_distance_m{0.0, 1.0, 2000.0, 0.0};  // most ignitions are human
  Ramp settlement_distance_m{0.0, 1.0, 3000.0, 0.0};
  double aspect_min = 0.3, aspect_max = 1.0;  // poleward slopes 0.3, equatorward-west 1.0
  bool southern_hemisphere = false;           // the sunny side faces north there
  // Hazard used where a layer has no data at a cell (documented in docs/FIRE_RISK.md).
  double defaults[kRiskInputs] = {0.5, 0.0, 0.65, 0.5, 0.0, 0.0, 0.0};
};

// Raw values of one ground cell; NaN marks a layer without data there.
struct RiskCell {
  double values[kRiskInputs];  // fuel hazard (already 0..1), slope deg, aspect deg, elevation m,
                               // road m, settlement m, history density (0..1)
};

double aspect_hazard(double aspect_deg, const FireRiskModel& model);
double sub_score(RiskInput input, double value, const FireRiskModel& model);
// Weighted mean of the sub-scores; `defaulted` gets a bit per layer that had no data.
double static_fire_risk(const RiskCell& cell, const FireRiskModel& model,
                        std::uint8_t* defaulted = nullptr);

// Slope (degrees) and aspect (degrees clockwise from grid north, the downhill direction) by
// Horn's 3x3 method; NaN at the edge and next to no data; aspect NaN where the slope is < 0.5 deg.
void slope_aspect(const HeightField& heights, std::vector<float>& slope_deg,
                  std::vector<float>& aspect_deg);

// Gaussian kernel density of points (local metres) on a grid, normalised to 1 at its maximum
// (all zero without points).
std::vector<float> kernel_density(const GridSpec& grid,
                                  const std::vector<Eigen::Vector2d>& points_m, double bandwidth_m);

// The weather's part: FRI = static * (alpha + (1 - alpha) * clamp(FWI / fwi_full, 0, 1)).
// Continuous in FWI so that neighbouring days do not jump a class step apart.
struct WeatherFactorModel {
  double alpha = 0.3;      // a wet day keeps 30 % of the static pattern
  double fwi_full = 50.0;  // EFFIS "extreme" starts at 50
};
double weather_factor(double fwi, const WeatherFactorModel& model);

enum class RiskClass { very_low, low, moderate, high, very_high };
RiskClass fri_class(double fri);  // fifths of [0, 1]
const char* to_string(RiskClass c);

// A raster on a regular latitude/longitude grid; (0, 0) is the centre of the north-west cell.
struct GeoRaster {
  double lat0_deg = 0, lon0_deg = 0, dlat_deg = 1, dlon_deg = 1;
  int cols = 0, rows = 0;
  std::vector<float> values;        // row-major, row 0 northernmost; NaN = none
  std::vector<std::uint8_t> flags;  // per cell, optional (e.g. defaulted-layer bits)
  double bilinear(double lat_deg, double lon_deg) const;       // NaN outside or next to NaN
  std::uint8_t flag_at(double lat_deg, double lon_deg) const;  // nearest; 0 outside
};

struct FriSampling {
  std::vector<float> fri;   // per pixel: NaN without ground point, 0 on water
  std::size_t outside = 0;  // ground pixels outside the static raster (took `outside_value`)
  std::size_t defaulted[kRiskInputs] = {};  // ground pixels where a layer had no data
};
// The twice-a-day refresh: resample the static index through the stored ground points.
FriSampling sample_fire_risk(const PresetMaps& geometry, const GeoRaster& static_fri, double factor,
                             float outside_value);

}  // namespace vigil::maps

namespace vigil::maps {

// Exact Euclidean distance (metres) from every cell to the nearest set cell of `mask`
// (Felzenszwalb & Huttenlocher 2012); +inf everywhere when no cell is set.
std::vector<float> distance_to_mask(const GridSpec& grid, const std::vector<std::uint8_t>& mask);

// Marks the cells a polyline passes through (sampled every half cell).
void rasterize_polyline(const GridSpec& grid, const std::vector<Eigen::Vector2d>& vertices,
                        std::vector<std::uint8_t>& mask);
// Marks the cells whose centre lies inside a polygon ring set (even-odd rule; holes included).
void rasterize_polygon(const GridSpec& grid, const std::vector<std::vector<Eigen::Vector2d>>& rings,
                       std::vector<std::uint8_t>& mask);

}  // namespace vigil::maps
