#include <cstdio>
#include <fstream>
#include <sstream>

#include "vigil/host/commands.hpp"
#include "vigil/host/site_file.hpp"
#include "vigil/host/weather_csv.hpp"

namespace vigil::host {
namespace {

std::string format_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

int risk_fwi(const RiskFwiArgs& args, std::ostream& out) {
  FwiRunOptions options;
  options.lat_deg = args.lat_deg;
  options.constants = parse_fwi_constants(args.constants);
  options.start = {args.ffmc0, args.dmc0, args.dc0};
  if (!(args.ffmc0 >= 0 && args.ffmc0 <= 101) || !(args.dmc0 >= 0) || !(args.dc0 >= 0))
    throw ConfigError("start-up codes must be FFMC 0..101, DMC >= 0, DC >= 0");

  const WeatherTable table = read_weather_csv(args.weather_path);
  const auto days = run_fwi(table, options);
  // Everything is computed before anything is written: a bad row leaves no partial output.
  std::ostringstream text;
  const char sep = table.separator;
  text << table.header_line;
  for (const char* name : {"ffmc", "dmc", "dc", "isi", "bui", "fwi", "dsr", "danger_class"})
    text << sep << name;
  text << "\n";
  for (std::size_t i = 0; i < days.size(); ++i) {
    const auto& d = days[i];
    text << table.lines[i];
    for (double v : {d.ffmc, d.dmc, d.dc, d.isi, d.bui, d.fwi, d.dsr})
      text << sep << format_number(v);
    text << sep << maps::to_string(maps::effis_danger_class(d.fwi)) << "\n";
  }
  if (args.out_path) {
    std::ofstream f(*args.out_path);
    if (!f || !(f << text.str())) throw ConfigError(*args.out_path + ": cannot write");
  } else {
    out << text.str();
  }
  return 0;
}

}  // namespace vigil::host
