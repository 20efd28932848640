// The FWI System against the cffdrs reference table, and single steps with the values written out.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "test_support.hpp"
#include "vigil/maps/fwi.hpp"

using namespace vigil::maps;

namespace {

std::vector<std::vector<std::string>> read_rows(const std::string& path, char separator) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, separator))
      cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// The table prints 4 significant figures: half a unit of the 4th.
double half_unit_of_4th_figure(double printed) {
  if (printed == 0.0) return 1e-12;
  return 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(printed))) - 3);
}

DailyWeather day(double t, double rh, double ws, double rain, int month) {
  return {t, rh, ws, rain, month};
}

}  // namespace

TEST_CASE("cffdrs test_fwi.csv reproduces fwi_01.csv in every column of every row", "[fwi]") {
  const std::string input = vigil::test::shared_data("fwi/cffdrs/test_fwi.csv");
  const std::string expected = vigil::test::shared_data("fwi/cffdrs/fwi_01.csv");
  if (input.empty() || expected.empty()) {
    WARN("SKIPPED: ../shared/data/fwi/cffdrs is absent; the FWI reference table was not checked");
    return;
  }
  const auto in = read_rows(input, ';');
  const auto out = read_rows(expected, ',');
  REQUIRE(in.size() == 48);
  REQUIRE(out.size() == in.size());
  FwiCodes codes;
  const char* names[] = {"FFMC", "DMC", "DC", "ISI", "BUI", "FWI", "DSR"};
  for (std::size_t r = 0; r < in.size(); ++r) {
    const double lat = std::stod(in[r][1]);
    const DailyWeather w = day(std::stod(in[r][5]), std::stod(in[r][6]), std::stod(in[r][7]),
                               std::stod(in[r][8]), std::stoi(in[r][3]));
    const FwiDay d = fwi_step(codes, w, lat);
    codes = d.codes();
    const double ours[] = {d.ffmc, d.dmc, d.dc, d.isi, d.bui, d.fwi, d.dsr};
    for (int c = 0; c < 7; ++c) {
      const double printed = std::stod(out[r][std::size_t(9 + c)]);
      INFO("row " << r + 1 << " " << names[c] << ": ours " << ours[c] << ", table " << printed);
      CHECK(std::abs(ours[c] - printed) <= half_unit_of_4th_figure(printed));
    }
  }
}

TEST_CASE("first day of the reference set to 6 figures", "[fwi]") {
  const FwiDay d = fwi_step({}, day(17, 42, 25, 0, 4), 40);
  CHECK(d.ffmc == Approx(87.6494).epsilon(1e-5));
  CHECK(d.dmc == Approx(8.54505).epsilon(1e-5));
  CHECK(d.dc == Approx(19.014).epsilon(1e-5));
  CHECK(d.isi == Approx(10.7762).epsilon(1e-5));
  CHECK(d.bui == Approx(8.49043).epsilon(1e-5));
  CHECK(d.fwi == Approx(10.0362).epsilon(1e-5));
  CHECK(d.dsr == Approx(1.61193).epsilon(1e-5));
  CHECK(effis_danger_class(d.fwi) == DangerClass::low);
}

TEST_CASE("Van Wagner's constants differ from cffdrs's by the documented amounts", "[fwi]") {
  const DailyWeather w = day(17, 42, 25, 0, 4);
  const double cffdrs = fine_fuel_moisture_code(85, w, FwiConstants::cffdrs);
  const double vw = fine_fuel_moisture_code(85, w, FwiConstants::van_wagner);
  CHECK(cffdrs != vw);
  CHECK(std::abs(cffdrs - vw) < 0.12);  // ALGORITHMS.md B.5: up to 0.12 on the test set
  const DailyWeather rain = day(10, 80, 10, 20, 6);
  const double dmc_c = duff_moisture_code(40, rain, 45, FwiConstants::cffdrs);
  const double dmc_v = duff_moisture_code(40, rain, 45, FwiConstants::van_wagner);
  CHECK(dmc_c != dmc_v);
  CHECK(std::abs(dmc_c - dmc_v) < 0.1);
}

TEST_CASE("rain thresholds: FFMC 0.5 mm, DMC 1.5 mm, DC 2.8 mm", "[fwi]") {
  // At or below a threshold the rain changes nothing; just above it, it wets.
  const DailyWeather dry = day(20, 40, 10, 0.0, 7);
  CHECK(fine_fuel_moisture_code(88, day(20, 40, 10, 0.5, 7), FwiConstants::cffdrs) ==
        fine_fuel_moisture_code(88, dry, FwiConstants::cffdrs));
  CHECK(fine_fuel_moisture_code(88, day(20, 40, 10, 0.6, 7), FwiConstants::cffdrs) <
        fine_fuel_moisture_code(88, dry, FwiConstants::cffdrs));
  CHECK(duff_moisture_code(30, day(20, 40, 10, 1.5, 7), 45, FwiConstants::cffdrs) ==
        duff_moisture_code(30, dry, 45, FwiConstants::cffdrs));
  CHECK(duff_moisture_code(30, day(20, 40, 10, 1.6, 7), 45, FwiConstants::cffdrs) <
        duff_moisture_code(30, dry, 45, FwiConstants::cffdrs));
  CHECK(drought_code(300, day(20, 40, 10, 2.8, 7), 45) == drought_code(300, dry, 45));
  CHECK(drought_code(300, day(20, 40, 10, 2.9, 7), 45) < drought_code(300, dry, 45));
  // Heavy rain on a dry duff: Eq. 11-15 by hand for P0 = 30, r = 10 mm (cffdrs forms).
  const double re = 0.92 * 10 - 1.27, mo = 20 + 280 / std::exp(0.023 * 30),
               b = 100 / (0.5 + 0.3 * 30);
  const double pr = 43.43 * (5.6348 - std::log(mo + 1000 * re / (48.77 + b * re) - 20));
  CHECK(duff_moisture_code(30, day(20, 40, 10, 10, 7), 45, FwiConstants::cffdrs) ==
        Approx(pr + 1.894 * 21.1 * 60 * 12.4 * 1e-4));
}

TEST_CASE("humidity 0 and 100 %, calm air", "[fwi]") {
  const double bone_dry = fine_fuel_moisture_code(85, day(30, 0, 0, 0, 7), FwiConstants::cffdrs);
  const double saturated = fine_fuel_moisture_code(85, day(30, 100, 0, 0, 7), FwiConstants::cffdrs);
  CHECK(bone_dry > 85);
  CHECK(bone_dry <= 101);
  CHECK(saturated < 85);
  CHECK(std::isfinite(saturated));
  // Calm air: f(W) = 1, so ISI = 0.208 f(F).
  const double m = 147.27723 * (101 - 90.0) / (59.5 + 90.0);
  CHECK(initial_spread_index(90, 0, FwiConstants::cffdrs) ==
        Approx(0.208 * 91.9 * std::exp(-0.1386 * m) * (1 + std::pow(m, 5.31) / 4.93e7)));
  CHECK(duff_moisture_code(10, day(20, 100, 5, 0, 7), 45, FwiConstants::cffdrs) ==
        10.0);  // no drying at 100 %
}

TEST_CASE("cold days: DMC below -1.1 C and DC below -2.8 C do not dry", "[fwi]") {
  CHECK(duff_moisture_code(20, day(-5, 30, 10, 0, 11), 45, FwiConstants::cffdrs) == 20.0);
  CHECK(duff_moisture_code(20, day(-1.1, 30, 10, 0, 11), 45, FwiConstants::cffdrs) == 20.0);
  CHECK(duff_moisture_code(20, day(-1.0, 30, 10, 0, 11), 45, FwiConstants::cffdrs) > 20.0);
  // January in the north: L_f = -1.6 and T clamped to -2.8, so V = 0 and DC stays.
  CHECK(drought_code(100, day(-10, 50, 10, 0, 1), 45) == 100.0);
  CHECK(drought_code(100, day(10, 50, 10, 0, 1), 45) == Approx(100 + 0.5 * (0.36 * 12.8 - 1.6)));
}

TEST_CASE("day length by hemisphere and latitude band", "[fwi]") {
  const DailyWeather january = day(25, 30, 10, 0, 1);
  const double drying_per_hour = 1.894 * 26.1 * 70 * 1e-4;
  CHECK(duff_moisture_code(0, january, 50, FwiConstants::cffdrs) == Approx(drying_per_hour * 6.5));
  CHECK(duff_moisture_code(0, january, 20, FwiConstants::cffdrs) == Approx(drying_per_hour * 7.9));
  CHECK(duff_moisture_code(0, january, 0, FwiConstants::cffdrs) == Approx(drying_per_hour * 9.0));
  CHECK(duff_moisture_code(0, january, -20, FwiConstants::cffdrs) ==
        Approx(drying_per_hour * 10.1));
  CHECK(duff_moisture_code(0, january, -35, FwiConstants::cffdrs) ==
        Approx(drying_per_hour * 11.5));
  const double v = 0.36 * 27.8;
  CHECK(drought_code(0, january, 45) == Approx(0.5 * (v - 1.6)));
  CHECK(drought_code(0, january, 0) == Approx(0.5 * (v + 1.4)));
  CHECK(drought_code(0, january, -35) == Approx(0.5 * (v + 6.4)));  // southern summer
}

TEST_CASE("BUI and FWI branches", "[fwi]") {
  CHECK(buildup_index(0, 0) == 0.0);
  CHECK(buildup_index(10, 100) == Approx(0.8 * 10 * 100 / (10 + 40)));  // P <= 0.4 D
  const double u = 0.8 * 60 * 100 / (60 + 40.0);                        // P > 0.4 D: Eq. 27b
  CHECK(buildup_index(60, 100) == Approx(60 - (0.92 + std::pow(0.0114 * 60, 1.7)) * (60 - u) / 60));
  CHECK(
      fire_weather_index(5, 100) ==
      Approx(std::exp(
          2.72 * std::pow(0.434 * std::log(0.5 * 1000 / (25 + 108.64 * std::exp(-2.3))), 0.647))));
  CHECK(fire_weather_index(0.1, 5) ==
        Approx(0.01 * (0.626 * std::pow(5, 0.809) + 2)));  // B <= 1: FWI = B
  CHECK(daily_severity_rating(10) == Approx(0.0272 * std::pow(10, 1.77)));
}

TEST_CASE("EFFIS danger classes", "[fwi]") {
  CHECK(effis_danger_class(0) == DangerClass::very_low);
  CHECK(effis_danger_class(5.19) == DangerClass::very_low);
  CHECK(effis_danger_class(5.2) == DangerClass::low);
  CHECK(effis_danger_class(11.2) == DangerClass::moderate);
  CHECK(effis_danger_class(21.3) == DangerClass::high);
  CHECK(effis_danger_class(38) == DangerClass::very_high);
  CHECK(effis_danger_class(50) == DangerClass::extreme);
  CHECK(std::string(to_string(DangerClass::very_high)) == "very_high");
}
