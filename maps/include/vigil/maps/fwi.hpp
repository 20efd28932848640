#pragma once
// The Canadian Forest Fire Weather Index System (Van Wagner & Pickett 1985; Van Wagner 1987),
// daily, from noon weather; ALGORITHMS.md B. Two constant sets: cffdrs's (the R package's, whose
// test table the tests reproduce) and Van Wagner 1987's. Day length by latitude and month for
// both hemispheres (Lawson & Armitage 2008, as cffdrs with lat.adjust = TRUE).

namespace vigil::maps {

enum class FwiConstants {
  cffdrs,     // 147.27723 in the FFMC conversion; DMC Eq. 12 as 20 + 280 / exp(0.023 P)
  van_wagner  // 147.2; DMC Eq. 12 as 20 + exp(5.6348 - P / 43.43), Eq. 15 as 244.72 - ...
};

struct DailyWeather {
  double temp_c = 0.0;    // noon temperature
  double rh_pct = 0.0;    // noon relative humidity, 0..100
  double wind_kmh = 0.0;  // noon 10-m open wind
  double rain_mm = 0.0;   // rain of the last 24 h
  int month = 1;          // 1..12
};

// The three moisture codes carried from day to day; defaults are the standard start-up values.
struct FwiCodes {
  double ffmc = 85.0;
  double dmc = 6.0;
  double dc = 15.0;
};

struct FwiDay {
  double ffmc, dmc, dc, isi, bui, fwi, dsr;
  FwiCodes codes() const { return {ffmc, dmc, dc}; }
};

double fine_fuel_moisture_code(double ffmc_yesterday, const DailyWeather& w, FwiConstants k);
double duff_moisture_code(double dmc_yesterday, const DailyWeather& w, double lat_deg,
                          FwiConstants k);
double drought_code(double dc_yesterday, const DailyWeather& w, double lat_deg);
double initial_spread_index(double ffmc, double wind_kmh, FwiConstants k);
double buildup_index(double dmc, double dc);
double fire_weather_index(double isi, double bui);
double daily_severity_rating(double fwi);

// One day of the whole system from yesterday's codes.
FwiDay fwi_step(const FwiCodes& yesterday, const DailyWeather& w, double lat_deg,
                FwiConstants k = FwiConstants::cffdrs);

// EFFIS fire danger classes from the FWI.
enum class DangerClass { very_low, low, moderate, high, very_high, extreme };
DangerClass effis_danger_class(double fwi);
const char* to_string(DangerClass c);

}  // namespace vigil::maps
