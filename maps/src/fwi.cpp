#include "vigil/maps/fwi.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace vigil::maps {
namespace {

double moisture_constant(FwiConstants k) {
  return k == FwiConstants::cffdrs ? 147.27723 : 147.2;
}

// Effective day length L_e (h) for the DMC, by latitude band (cffdrs duff_moisture_code.r).
double dmc_day_length(double lat_deg, int month) {
  static constexpr std::array<double, 12> kNorth46 = {6.5,  7.5,  9.0, 12.8, 13.9, 13.9,
                                                      12.4, 10.9, 9.4, 8.0,  7.0,  6.0};
  static constexpr std::array<double, 12> kNorth20 = {7.9,  8.4, 8.9, 9.5, 9.9, 10.2,
                                                      10.1, 9.7, 9.1, 8.6, 8.1, 7.8};
  static constexpr std::array<double, 12> kSouth20 = {10.1, 9.6, 9.1, 8.5, 8.1, 7.8,
                                                      7.9,  8.3, 8.9, 9.4, 9.9, 10.2};
  static constexpr std::array<double, 12> kSouth40 = {11.5, 10.5, 9.2, 7.9,  6.8,  6.2,
                                                      6.5,  7.4,  8.7, 10.0, 11.2, 11.8};
  const std::size_t m = std::size_t(std::clamp(month, 1, 12) - 1);
  if (lat_deg > 30) return kNorth46[m];
  if (lat_deg > 10) return kNorth20[m];
  if (lat_deg > -10) return 9.0;
  if (lat_deg > -30) return kSouth20[m];
  return kSouth40[m];
}

// Day-length factor L_f for the DC (cffdrs drought_code.r).
double dc_day_length_factor(double lat_deg, int month) {
  static constexpr std::array<double, 12> kNorth = {-1.6, -1.6, -1.6, 0.9, 3.8,  5.8,
                                                    6.4,  5.0,  2.4,  0.4, -1.6, -1.6};
  static constexpr std::array<double, 12> kSouth = {6.4,  5.0,  2.4,  0.4, -1.6, -1.6,
                                                    -1.6, -1.6, -1.6, 0.9, 3.8,  5.8};
  const std::size_t m = std::size_t(std::clamp(month, 1, 12) - 1);
  if (lat_deg > 20) return kNorth[m];
  if (lat_deg > -20) return 1.4;
  return kSouth[m];
}

}  // namespace

double fine_fuel_moisture_code(double ffmc_yesterday, const DailyWeather& w, FwiConstants k) {
  const double c = moisture_constant(k);
  const double rh = w.rh_pct, t = w.temp_c;
  double mo = c * (101.0 - ffmc_yesterday) / (59.5 + ffmc_yesterday);  // Eq. 1
  if (w.rain_mm > 0.5) {
    const double rf = w.rain_mm - 0.5;  // Eq. 2: rain intercepted by the canopy
    double wetting =
        42.5 * rf * std::exp(-100.0 / (251.0 - mo)) * (1.0 - std::exp(-6.93 / rf));   // Eq. 3a
    if (mo > 150.0) wetting += 0.0015 * (mo - 150.0) * (mo - 150.0) * std::sqrt(rf);  // Eq. 3b
    mo = std::min(mo + wetting, 250.0);
  }
  const double humidity_term = 0.18 * (21.1 - t) * (1.0 - std::exp(-0.115 * rh));
  const double ed =
      0.942 * std::pow(rh, 0.679) + 11.0 * std::exp((rh - 100.0) / 10.0) + humidity_term;  // Eq. 4
  const double ew =
      0.618 * std::pow(rh, 0.753) + 10.0 * std::exp((rh - 100.0) / 10.0) + humidity_term;  // Eq. 5
  const double wind_root = std::sqrt(w.wind_kmh);
  double m = mo;
  if (mo > ed) {  // drying, Eq. 6a, 6b, 8
    const double ko = 0.424 * (1.0 - std::pow(rh / 100.0, 1.7)) +
                      0.0694 * wind_root * (1.0 - std::pow(rh / 100.0, 8));
    const double kd = ko * 0.581 * std::exp(0.0365 * t);
    m = ed + (mo - ed) * std::pow(10.0, -kd);
  } else if (mo < ew) {  // wetting, Eq. 7a, 7b, 9
    const double dry = (100.0 - rh) / 100.0;
    const double kl =
        0.424 * (1.0 - std::pow(dry, 1.7)) + 0.0694 * wind_root * (1.0 - std::pow(dry, 8));
    const double kw = kl * 0.581 * std::exp(0.0365 * t);
    m = ew - (ew - mo) * std::pow(10.0, -kw);
  }
  return std::clamp(59.5 * (250.0 - m) / (c + m), 0.0, 101.0);  // Eq. 10
}

double duff_moisture_code(double dmc_yesterday, const DailyWeather& w, double lat_deg,
                          FwiConstants k) {
  const double t = std::max(w.temp_c, -1.1);
  double po = dmc_yesterday;
  if (w.rain_mm > 1.5) {
    const double re = 0.92 * w.rain_mm - 1.27;  // Eq. 11
    const double mo = k == FwiConstants::cffdrs ? 20.0 + 280.0 / std::exp(0.023 * po)
                                                : 20.0 + std::exp(5.6348 - po / 43.43);  // Eq. 12
    const double b = po <= 33.0   ? 100.0 / (0.5 + 0.3 * po)
                     : po <= 65.0 ? 14.0 - 1.3 * std::log(po)
                                  : 6.2 * std::log(po) - 17.2;  // Eq. 13a-c
    const double mr = mo + 1000.0 * re / (48.77 + b * re);      // Eq. 14
    const double pr = k == FwiConstants::cffdrs ? 43.43 * (5.6348 - std::log(mr - 20.0))
                                                : 244.72 - 43.43 * std::log(mr - 20.0);  // Eq. 15
    po = std::max(pr, 0.0);
  }
  const double drying = 1.894 * (t + 1.1) * (100.0 - w.rh_pct) * dmc_day_length(lat_deg, w.month) *
                        1e-4;  // Eq. 16-17
  return std::max(po + drying, 0.0);
}

double drought_code(double dc_yesterday, const DailyWeather& w, double lat_deg) {
  const double t = std::max(w.temp_c, -2.8);
  double d = dc_yesterday;
  if (w.rain_mm > 2.8) {
    const double rd = 0.83 * w.rain_mm - 1.27;                       // Eq. 18
    const double qo = 800.0 * std::exp(-d / 400.0);                  // Eq. 19
    d = std::max(d - 400.0 * std::log(1.0 + 3.937 * rd / qo), 0.0);  // Eq. 20-21
  }
  const double v =
      std::max(0.36 * (t + 2.8) + dc_day_length_factor(lat_deg, w.month), 0.0);  // Eq. 22
  return std::max(d + 0.5 * v, 0.0);                                             // Eq. 23
}

double initial_spread_index(double ffmc, double wind_kmh, FwiConstants k) {
  const double m = moisture_constant(k) * (101.0 - ffmc) / (59.5 + ffmc);
  const double f_wind = std::exp(0.05039 * wind_kmh);  // Eq. 24
  const double f_moisture =
      91.9 * std::exp(-0.1386 * m) * (1.0 + std::pow(m, 5.31) / 4.93e7);  // Eq. 25
  return 0.208 * f_wind * f_moisture;                                     // Eq. 26
}

double buildup_index(double dmc, double dc) {
  if (dmc == 0.0 && dc == 0.0) return 0.0;
  const double u = 0.8 * dmc * dc / (dmc + 0.4 * dc);  // Eq. 27a
  if (u >= dmc) return u;
  // Eq. 27b, for P > 0.4 D
  const double p = (dmc - u) / dmc;
  return std::max(dmc - (0.92 + std::pow(0.0114 * dmc, 1.7)) * p, 0.0);
}

double fire_weather_index(double isi, double bui) {
  const double f_duff = bui > 80.0 ? 1000.0 / (25.0 + 108.64 * std::exp(-0.023 * bui))
                                   : 0.626 * std::pow(bui, 0.809) + 2.0;       // Eq. 28a-b
  const double b = 0.1 * isi * f_duff;                                         // Eq. 29
  return b > 1.0 ? std::exp(2.72 * std::pow(0.434 * std::log(b), 0.647)) : b;  // Eq. 30a-b
}

double daily_severity_rating(double fwi) {
  return 0.0272 * std::pow(fwi, 1.77);
}  // Eq. 31

FwiDay fwi_step(const FwiCodes& y, const DailyWeather& w, double lat_deg, FwiConstants k) {
  FwiDay d{};
  d.ffmc = fine_fuel_moisture_code(y.ffmc, w, k);
  d.dmc = duff_moisture_code(y.dmc, w, lat_deg, k);
  d.dc = drought_code(y.dc, w, lat_deg);
  d.isi = initial_spread_index(d.ffmc, w.wind_kmh, k);
  d.bui = buildup_index(d.dmc, d.dc);
  d.fwi = fire_weather_index(d.isi, d.bui);
  d.dsr = daily_severity_rating(d.fwi);
  return d;
}

DangerClass effis_danger_class(double fwi) {
  if (fwi < 5.2) return DangerClass::very_low;
  if (fwi < 11.2) return DangerClass::low;
  if (fwi < 21.3) return DangerClass::moderate;
  if (fwi < 38.0) return DangerClass::high;
  if (fwi < 50.0) return DangerClass::very_high;
  return DangerClass::extreme;
}

const char* to_string(DangerClass c) {
  switch (c) {
    case DangerClass::very_low:
      return "very_low";
    case DangerClass::low:
      return "low";
    case DangerClass::moderate:
      return "moderate";
    case DangerClass::high:
      return "high";
    case DangerClass::very_high:
      return "very_high";
    case DangerClass::extreme:
      return "extreme";
  }
  return "?";
}

}  // namespace vigil::maps
