#include "vigil/maps/fire_risk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vigil::maps {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / M_PI;
}  // namespace

double Ramp::operator()(double x) const {
  if (x1 == x0) return x < x0 ? s0 : s1;
  const double t = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
  return s0 + t * (s1 - s0);
}

const char* to_string(RiskInput input) {
  static const char* names[] = {"fuel",  "slope",       "aspect", "elevation",
                                "roads", "settlements", "history"};
  return names[std::size_t(input)];
}

double aspect_hazard(double aspect_deg, const FireRiskModel& m) {
  // Highest on south-west-facing slopes (afternoon sun on dry fuel): 225 deg in the north,
  // 315 deg in the south; lowest opposite; cosine in between.
  const double peak = m.southern_hemisphere ? 315.0 : 225.0;
  const double c = std::cos((aspect_deg - peak) / kDegPerRad);
  return m.aspect_min + (m.aspect_max - m.aspect_min) * 0.5 * (1.0 + c);
}

double sub_score(RiskInput input, double v, const FireRiskModel& m) {
  switch (input) {
    case RiskInput::fuel:
      return std::clamp(v, 0.0, 1.0);
    case RiskInput::slope:
      return m.slope_deg(v);
    case RiskInput::aspect:
      return aspect_hazard(v, m);
    case RiskInput::elevation:
      return m.elevation_m(v);
    case RiskInput::roads:
      return m.road_distance_m(v);
    case RiskInput::settlements:
      return m.settlement_distance_m(v);
    case RiskInput::history:
      return std::clamp(v, 0.0, 1.0);
  }
  return 0.0;
}

double static_fire_risk(const RiskCell& cell, const FireRiskModel& m, std::uint8_t* defaulted) {
  double sum = 0.0, weights = 0.0;
  std::uint8_t missing = 0;
  for (int k = 0; k < kRiskInputs; ++k) {
    if (m.weights[k] <= 0.0) continue;
    const double v = cell.values[k];
    double score;
    if (std::isnan(v)) {
      score = m.defaults[k];
      // Flat ground has a slope but no aspect: neutral, and not a gap in the data.
      const bool flat =
          RiskInput(k) == RiskInput::aspect && !std::isnan(cell.values[int(RiskInput::slope)]);
      if (!flat) missing |= std::uint8_t(1u << k);
    } else {
      score = sub_score(RiskInput(k), v, m);
    }
    sum += m.weights[k] * score;
    weights += m.weights[k];
  }
  if (defaulted) *defaulted = missing;
  return weights > 0.0 ? sum / weights : 0.0;
}

void slope_aspect(const HeightField& hf, std::vector<float>& slope_deg,
                  std::vector<float>& aspect_deg) {
  const GridSpec& g = hf.grid;
  slope_deg.assign(g.size(), float(kNaN));
  aspect_deg.assign(g.size(), float(kNaN));
  const double s = g.spacing_m;
  for (int r = 1; r + 1 < g.rows; ++r) {
    for (int c = 1; c + 1 < g.cols; ++c) {
      // Rows grow northwards here: "up" in the grid is north.
      const double a = hf.at(c - 1, r + 1), b = hf.at(c, r + 1), cc = hf.at(c + 1, r + 1);
      const double d = hf.at(c - 1, r), f = hf.at(c + 1, r);
      const double gg = hf.at(c - 1, r - 1), h = hf.at(c, r - 1), i = hf.at(c + 1, r - 1);
      const double dz_de = ((cc + 2 * f + i) - (a + 2 * d + gg)) / (8 * s);
      const double dz_dn = ((a + 2 * b + cc) - (gg + 2 * h + i)) / (8 * s);
      if (std::isnan(dz_de) || std::isnan(dz_dn)) continue;
      const std::size_t k = std::size_t(r) * g.cols + c;
      const double slope = std::atan(std::hypot(dz_de, dz_dn)) * kDegPerRad;
      slope_deg[k] = float(slope);
      if (slope >= 0.5) {
        // The direction the slope faces (downhill), clockwise from north.
        const double aspect = std::atan2(-dz_de, -dz_dn) * kDegPerRad;
        aspect_deg[k] = float(aspect < 0 ? aspect + 360.0 : aspect);
      }
    }
  }
}

std::vector<float> kernel_density(const GridSpec& g, const std::vector<Eigen::Vector2d>& points,
                                  double bandwidth_m) {
  std::vector<double> density(g.size(), 0.0);
  const int reach = int(std::ceil(3.0 * bandwidth_m / g.spacing_m));
  for (const auto& p : points) {
    const int pc = int(std::lround(g.col_of(p.x()))), pr = int(std::lround(g.row_of(p.y())));
    for (int r = std::max(0, pr - reach); r <= std::min(g.rows - 1, pr + reach); ++r)
      for (int c = std::max(0, pc - reach); c <= std::min(g.cols - 1, pc + reach); ++c) {
        const double de = g.east_of(c) - p.x(), dn = g.north_of(r) - p.y();
        density[std::size_t(r) * g.cols + c] +=
            std::exp(-0.5 * (de * de + dn * dn) / (bandwidth_m * bandwidth_m));
      }
  }
  const double peak = *std::max_element(density.begin(), density.end());
  std::vector<float> out(g.size(), 0.0f);
  if (peak > 0)
    for (std::size_t k = 0; k < out.size(); ++k)
      out[k] = float(density[k] / peak);
  return out;
}

double weather_factor(double fwi, const WeatherFactorModel& m) {
  return m.alpha + (1.0 - m.alpha) * std::clamp(fwi / m.fwi_full, 0.0, 1.0);
}

RiskClass fri_class(double fri) {
  if (fri < 0.2) return RiskClass::very_low;
  if (fri < 0.4) return RiskClass::low;
  if (fri < 0.6) return RiskClass::moderate;
  if (fri < 0.8) return RiskClass::high;
  return RiskClass::very_high;
}

const char* to_string(RiskClass c) {
  switch (c) {
    case RiskClass::very_low:
      return "very_low";
    case RiskClass::low:
      return "low";
    case RiskClass::moderate:
      return "moderate";
    case RiskClass::high:
      return "high";
    case RiskClass::very_high:
      return "very_high";
  }
  return "?";
}

double GeoRaster::bilinear(double lat, double lon) const {
  const double x = (lon - lon0_deg) / dlon_deg, y = (lat0_deg - lat) / dlat_deg;
  if (!(x >= 0 && y >= 0 && x <= cols - 1 && y <= rows - 1)) return kNaN;
  const int c = std::min(int(x), cols - 2), r = std::min(int(y), rows - 2);
  const double a = x - c, b = y - r;
  auto v = [&](int cc, int rr) { return double(values[std::size_t(rr) * cols + cc]); };
  return (v(c, r) * (1 - a) + v(c + 1, r) * a) * (1 - b) +
         (v(c, r + 1) * (1 - a) + v(c + 1, r + 1) * a) * b;
}

std::uint8_t GeoRaster::flag_at(double lat, double lon) const {
  if (flags.empty()) return 0;
  const long c = std::lround((lon - lon0_deg) / dlon_deg),
             r = std::lround((lat0_deg - lat) / dlat_deg);
  if (c < 0 || r < 0 || c >= cols || r >= rows) return 0;
  return flags[std::size_t(r) * cols + std::size_t(c)];
}

FriSampling sample_fire_risk(const PresetMaps& g, const GeoRaster& raster, double factor,
                             float outside_value) {
  FriSampling out;
  const std::size_t n = g.pixel_class.size();
  out.fri.assign(n, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < n; ++i) {
    const PixelClass cls = g.pixel_class[i];
    if (cls == PixelClass::water) out.fri[i] = 0.0f;  // nothing burns on water
    if (cls != PixelClass::terrain) continue;
    const double s = raster.bilinear(g.lat_deg[i], g.lon_deg[i]);
    if (std::isnan(s)) {
      out.fri[i] = outside_value;
      ++out.outside;
      continue;
    }
    out.fri[i] = float(std::clamp(s * factor, 0.0, 1.0));
    if (const std::uint8_t bits = raster.flag_at(g.lat_deg[i], g.lon_deg[i]))
      for (int k = 0; k < kRiskInputs; ++k)
        out.defaulted[k] += (bits >> k) & 1u;
  }
  return out;
}

}  // namespace vigil::maps

namespace vigil::maps {
namespace {

// Squared distances along one line (Felzenszwalb & Huttenlocher): f holds 0 at set cells and a
// huge value elsewhere (in cells squared); the lower envelope of parabolas gives the transform.
constexpr double kFar = 1e18;

void distance_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                 std::vector<double>& z) {
  const int n = int(f.size());
  auto at = [&](int q) { return f[std::size_t(q)] + double(q) * q; };
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = (at(q) - at(v[std::size_t(k)])) / (2.0 * (q - v[std::size_t(k)]));
    while (s <= z[std::size_t(k)]) {
      --k;
      s = (at(q) - at(v[std::size_t(k)])) / (2.0 * (q - v[std::size_t(k)]));
    }
    ++k;
    v[std::size_t(k)] = q;
    z[std::size_t(k)] = s;
    z[std::size_t(k) + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[std::size_t(k) + 1] < q)
      ++k;
    const int p = v[std::size_t(k)];
    d[std::size_t(q)] = double(q - p) * (q - p) + f[std::size_t(p)];
  }
}

}  // namespace

std::vector<float> distance_to_mask(const GridSpec& g, const std::vector<std::uint8_t>& mask) {
  std::vector<double> squared(g.size());
  for (std::size_t k = 0; k < squared.size(); ++k)
    squared[k] = mask[k] ? 0.0 : kFar;
  const std::size_t longest = std::size_t(std::max(g.cols, g.rows));
  std::vector<double> f, d, z(longest + 1);
  std::vector<int> v(longest);
  f.resize(std::size_t(g.rows));
  d.resize(std::size_t(g.rows));
  for (int c = 0; c < g.cols; ++c) {  // columns first, then rows
    for (int r = 0; r < g.rows; ++r)
      f[std::size_t(r)] = squared[std::size_t(r) * g.cols + c];
    distance_1d(f, d, v, z);
    for (int r = 0; r < g.rows; ++r)
      squared[std::size_t(r) * g.cols + c] = d[std::size_t(r)];
  }
  std::vector<float> out(g.size());
  f.resize(std::size_t(g.cols));
  d.resize(std::size_t(g.cols));
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c)
      f[std::size_t(c)] = squared[std::size_t(r) * g.cols + c];
    distance_1d(f, d, v, z);
    for (int c = 0; c < g.cols; ++c)
      out[std::size_t(r) * g.cols + c] = d[std::size_t(c)] >= kFar / 2
                                             ? std::numeric_limits<float>::infinity()
                                             : float(std::sqrt(d[std::size_t(c)]) * g.spacing_m);
  }
  return out;
}

void rasterize_polyline(const GridSpec& g, const std::vector<Eigen::Vector2d>& vertices,
                        std::vector<std::uint8_t>& mask) {
  auto mark = [&](const Eigen::Vector2d& p) {
    const long c = std::lround(g.col_of(p.x())), r = std::lround(g.row_of(p.y()));
    if (c >= 0 && r >= 0 && c < g.cols && r < g.rows)
      mask[std::size_t(r) * g.cols + std::size_t(c)] = 1;
  };
  if (vertices.size() == 1) mark(vertices[0]);
  for (std::size_t k = 1; k < vertices.size(); ++k) {
    const Eigen::Vector2d a = vertices[k - 1], b = vertices[k];
    const int steps = std::max(1, int(std::ceil(2.0 * (b - a).norm() / g.spacing_m)));
    for (int s = 0; s <= steps; ++s)
      mark(a + (b - a) * (double(s) / steps));
  }
}

void rasterize_polygon(const GridSpec& g, const std::vector<std::vector<Eigen::Vector2d>>& rings,
                       std::vector<std::uint8_t>& mask) {
  for (int r = 0; r < g.rows; ++r) {
    const double y = g.north_of(r);
    std::vector<double> crossings;
    for (const auto& ring : rings)
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const Eigen::Vector2d a = ring[k], b = ring[(k + 1) % ring.size()];
        if ((a.y() <= y) != (b.y() <= y))
          crossings.push_back(a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
      }
    std::sort(crossings.begin(), crossings.end());
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      const int c0 = std::max(0, int(std::ceil(g.col_of(crossings[k]))));
      const int c1 = std::min(g.cols - 1, int(std::floor(g.col_of(crossings[k + 1]))));
      for (int c = c0; c <= c1; ++c)
        mask[std::size_t(r) * g.cols + c] = 1;
    }
  }
}

}  // namespace vigil::maps
