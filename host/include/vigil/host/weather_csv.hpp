#pragma once
// Daily noon weather as CSV, with columns named like the cffdrs test data (long, lat, yr, mon,
// day, temp, rh, ws, prec; any case; ',' or ';'). Every error names the file, the row and the
// column; nothing is produced from a file with an error.

#include <optional>
#include <string>
#include <vector>

#include "vigil/maps/fwi.hpp"

namespace vigil::host {

struct WeatherRow {
  int line = 0;  // 1-based line in the file
  int year = 0, month = 0, day = 0;
  std::optional<double> lat_deg, lon_deg;
  maps::DailyWeather weather;
};

struct WeatherTable {
  std::string path;
  char separator = ',';
  std::string header_line;
  std::vector<std::string> lines;  // each row as written, for output with appended columns
  std::vector<WeatherRow> rows;
};

WeatherTable read_weather_csv(const std::string& path);
WeatherTable parse_weather_csv(const std::string& text, const std::string& path_for_messages);

struct FwiRunOptions {
  std::optional<double> lat_deg;  // overrides the file's lat column
  maps::FwiConstants constants = maps::FwiConstants::cffdrs;
  maps::FwiCodes start;  // start-up codes (85, 6, 15)
};
// Latitude used when neither the file nor the options give one (cffdrs's default).
inline constexpr double kDefaultFwiLatitudeDeg = 55.0;

// "cffdrs" or "vanwagner"; anything else is a ConfigError.
maps::FwiConstants parse_fwi_constants(const std::string& name);

// The FWI System day after day over the table's rows, codes carried over.
std::vector<maps::FwiDay> run_fwi(const WeatherTable& table, const FwiRunOptions& options);

}  // namespace vigil::host
