#include "vigil/host/weather_csv.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

#include "toml_reader.hpp"
#include "vigil/host/site_file.hpp"

namespace vigil::host {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\"");
  const auto e = s.find_last_not_of(" \t\r\"");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, separator))
    cells.push_back(trim(cell));
  if (!line.empty() && line.back() == separator) cells.emplace_back();
  return cells;
}

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
long days_from_civil(int y, int m, int d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

bool valid_date(int y, int m, int d) {
  if (m < 1 || m > 12 || d < 1) return false;
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  return d <= kDays[m - 1] + (m == 2 && leap);
}

}  // namespace

WeatherTable parse_weather_csv(const std::string& text, const std::string& path) {
  WeatherTable t;
  t.path = path;
  std::stringstream in(text);
  std::string line;
  int line_no = 0;
  auto fail = [&](int at, const std::string& what) -> void {
    throw ConfigError(path + ":" + std::to_string(at) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) throw ConfigError(path + ": the weather file is empty");
  t.header_line = line;
  t.separator =
      std::count(line.begin(), line.end(), ';') > std::count(line.begin(), line.end(), ',') ? ';'
                                                                                            : ',';
  const auto header = split(line, t.separator);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i)
    column[lower(header[i])] = i;
  for (const char* required : {"yr", "mon", "day", "temp", "rh", "ws", "prec"})
    if (!column.count(required))
      fail(line_no, std::string("missing column '") + required +
                        "' (need yr, mon, day, temp, rh, ws, prec)");

  std::optional<long> previous_day;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const auto cells = split(line, t.separator);
    if (cells.size() != header.size())
      fail(line_no, "has " + std::to_string(cells.size()) + " cells, the header " +
                        std::to_string(header.size()));
    auto number = [&](const char* name, double lo, double hi) {
      const std::string& cell = cells[column.at(name)];
      double v = 0.0;
      const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (ec != std::errc() || end != cell.data() + cell.size() || cell.empty())
        fail(line_no, std::string("column '") + name + "': '" + cell + "' is not a number");
      if (!(v >= lo && v <= hi)) {
        std::ostringstream s;
        s << "column '" << name << "': " << cell << " is outside [" << lo << ", " << hi << "]";
        fail(line_no, s.str());
      }
      return v;
    };
    WeatherRow r;
    r.line = line_no;
    r.year = int(number("yr", 1800, 2500));
    r.month = int(number("mon", 1, 12));
    r.day = int(number("day", 1, 31));
    if (!valid_date(r.year, r.month, r.day))
      fail(line_no, "column 'day': " + std::to_string(r.year) + "-" + std::to_string(r.month) +
                        "-" + std::to_string(r.day) + " is not a date");
    r.weather = {number("temp", -60, 60), number("rh", 0, 100), number("ws", 0, 300),
                 number("prec", 0, 1000), r.month};
    if (column.count("lat")) r.lat_deg = number("lat", -90, 90);
    if (column.count("long")) r.lon_deg = number("long", -180, 180);
    const long today = days_from_civil(r.year, r.month, r.day);
    // The codes carry over from one day to the next: a gap or a repeat would silently skip drying.
    if (previous_day && today != *previous_day + 1)
      fail(line_no, today <= *previous_day
                        ? "column 'day': the date repeats or goes back"
                        : "column 'day': " + std::to_string(today - *previous_day - 1) +
                              " day(s) missing before this row");
    previous_day = today;
    t.lines.push_back(line);
    t.rows.push_back(r);
  }
  if (t.rows.empty()) throw ConfigError(path + ": the weather file has no rows");
  return t;
}

WeatherTable read_weather_csv(const std::string& path) {
  return parse_weather_csv(read_config_text(path, "weather file"), path);
}

maps::FwiConstants parse_fwi_constants(const std::string& name) {
  if (name == "cffdrs") return maps::FwiConstants::cffdrs;
  if (name == "vanwagner") return maps::FwiConstants::van_wagner;
  throw ConfigError("--constants must be cffdrs or vanwagner, not '" + name + "'");
}

std::vector<maps::FwiDay> run_fwi(const WeatherTable& table, const FwiRunOptions& options) {
  std::vector<maps::FwiDay> days;
  maps::FwiCodes codes = options.start;
  for (const auto& r : table.rows) {
    const double lat = options.lat_deg.value_or(r.lat_deg.value_or(kDefaultFwiLatitudeDeg));
    days.push_back(maps::fwi_step(codes, r.weather, lat, options.constants));
    codes = days.back().codes();
  }
  return days;
}

}  // namespace vigil::host
