// Weather CSV: the cffdrs column names in any case and either separator; errors naming row and
// column; `vigil risk fwi` writes nothing when the input has an error.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include "expect_error.hpp"

#include "test_support.hpp"
#include "vigil/host/site_file.hpp"
#include "vigil/host/weather_csv.hpp"

using namespace vigil::host;

namespace {

const std::string kGood =
    "long,lat,yr,mon,day,temp,rh,ws,prec\n"
    "-100,40,1985,4,13,17,42,25,0\n"
    "-100,40,1985,4,14,20,21,25,2.4\n"
    "-100,40,1985,4,15,8.5,40,17,0\n";

std::string error_of(const std::string& text) {
  return vigil::test::message_of<ConfigError>([&] { parse_weather_csv(text, "w.csv"); });
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("cffdrs columns in any case, comma or semicolon", "[weather]") {
  const auto t = parse_weather_csv(kGood, "w.csv");
  REQUIRE(t.rows.size() == 3);
  CHECK(t.separator == ',');
  CHECK(t.rows[1].weather.rain_mm == 2.4);
  CHECK(t.rows[1].lat_deg.value() == 40.0);
  CHECK(t.rows[2].line == 4);
  std::string upper = kGood;
  std::replace(upper.begin(), upper.end(), ',', ';');
  upper =
      replace(upper, "long;lat;yr;mon;day;temp;rh;ws;prec", "LONG;LAT;YR;MON;DAY;TEMP;RH;WS;PREC");
  const auto u = parse_weather_csv(upper, "w.csv");
  CHECK(u.separator == ';');
  CHECK(u.rows[0].weather.temp_c == 17.0);
  // The FWI over the rows, codes carried from day to day.
  const auto days = run_fwi(t, {});
  CHECK(days[0].ffmc == Approx(87.6494).epsilon(1e-5));
  CHECK(days[1].dmc == Approx(10.4019).epsilon(1e-5));  // fwi_01.csv row 2: 10.4
}

TEST_CASE("bad weather rows are refused with the row and the column", "[weather]") {
  CHECK_THAT(error_of(replace(kGood, "long,lat,yr,mon,day,temp,rh,ws,prec",
                              "long,lat,yr,mon,day,temp,ws,prec")),
             Catch::StartsWith("w.csv:1:") && Catch::Contains("missing column 'rh'"));
  CHECK_THAT(
      error_of(replace(kGood, "20,21,25,2.4", "20,abc,25,2.4")),
      Catch::StartsWith("w.csv:3:") && Catch::Contains("column 'rh': 'abc' is not a number"));
  CHECK_THAT(
      error_of(replace(kGood, "8.5,40,17,0", "8.5,130,17,0")),
      Catch::StartsWith("w.csv:4:") && Catch::Contains("column 'rh': 130 is outside [0, 100]"));
  CHECK_THAT(error_of(replace(kGood, "1985,4,15", "1985,4,17")),
             Catch::StartsWith("w.csv:4:") && Catch::Contains("2 day(s) missing"));
  CHECK_THAT(error_of(replace(kGood, "1985,4,15", "1985,4,14")),
             Catch::Contains("repeats or goes back"));
  CHECK_THAT(error_of(replace(kGood, "1985,4,15", "1985,2,30")), Catch::Contains("is not a date"));
  CHECK_THAT(
      error_of(replace(kGood, "-100,40,1985,4,15,8.5,40,17,0", "-100,40,1985,4,15,8.5,40,17")),
      Catch::StartsWith("w.csv:4:") && Catch::Contains("cells"));
  CHECK_THAT(error_of("yr,mon,day,temp,rh,ws,prec\n"), Catch::Contains("no rows"));
}

TEST_CASE("vigil risk fwi appends the indices and writes nothing on bad input", "[weather][cli]") {
  vigil::test::TempDir dir;
  std::ofstream(dir.file("good.csv")) << kGood;
  const auto ok = vigil::test::run_command(std::string(VIGIL_BINARY) + " risk fwi --weather " +
                                           dir.file("good.csv") + " --out " + dir.file("out.csv"));
  REQUIRE(ok.exit_code == 0);
  std::ifstream in(dir.file("out.csv"));
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  CHECK(header == "long,lat,yr,mon,day,temp,rh,ws,prec,ffmc,dmc,dc,isi,bui,fwi,dsr,danger_class");
  CHECK(first ==
        "-100,40,1985,4,13,17,42,25,0,87.6494,8.54505,19.014,10.7762,8.49043,10.0362,1.61193,low");

  std::ofstream(dir.file("bad.csv")) << replace(kGood, "8.5,40,17,0", "8.5,130,17,0");
  const auto bad =
      vigil::test::run_command(std::string(VIGIL_BINARY) + " risk fwi --weather " +
                               dir.file("bad.csv") + " --out " + dir.file("bad-out.csv"));
  CHECK(bad.exit_code != 0);
  CHECK_THAT(bad.output, Catch::Contains("bad.csv:4: column 'rh': 130 is outside [0, 100]"));
  CHECK_FALSE(std::filesystem::exists(dir.file("bad-out.csv")));

  const auto vw =
      vigil::test::run_command(std::string(VIGIL_BINARY) +
                               " risk fwi --constants vanwagner --weather " + dir.file("good.csv"));
  CHECK_THAT(vw.output, Catch::Contains(",87.693,"));  // 147.2 instead of 147.27723
  CHECK(vigil::test::run_command(std::string(VIGIL_BINARY) +
                                 " risk fwi --constants other --weather " + dir.file("good.csv"))
            .exit_code != 0);
}
