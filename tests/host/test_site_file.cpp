// The site file: the documented keys, and every error naming the file, line and field.
#include <catch2/catch.hpp>

#include "expect_error.hpp"

#include "vigil/host/site_file.hpp"

using namespace vigil::host;

namespace {

const std::string kValid = R"([site]
id = "pfaender"
lat_deg = 47.5065
lon_deg = 9.7802
ground_elevation_m = 1060
mast_height_m = 12.0

[terrain]
refraction_k = 0.13
max_range_m = 40000

[[cameras]]
id = "cam0"
width_px = 1200
height_px = 676
fx_px = 1423.0
fy_px = 1423.0
cx_px = 600.0
cy_px = 338.0
distortion = [0.1, -0.01, 0.0, 0.0, 0.001]

[[cameras.presets]]
id = "p01"
pan_deg = 250.0
tilt_deg = -2.0
roll_deg = 0.0

[[cameras.presets]]
id = "p02"
pan_deg = 300
tilt_deg = -3.5
fx_px = 2800.0
fy_px = 2800.0
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  return vigil::test::message_of<ConfigError>([&] { parse_site_text(text, "site.toml"); });
}

}  // namespace

TEST_CASE("a valid site file parses into typed config", "[site_file]") {
  const SiteConfig s = parse_site_text(kValid, "site.toml");
  CHECK(s.id == "pfaender");
  CHECK(s.lat_deg == 47.5065);
  CHECK(s.ground_elevation_m.value() == 1060.0);
  CHECK(s.mast_height_m == 12.0);
  CHECK(s.refraction_k == 0.13);
  REQUIRE(s.cameras.size() == 1);
  const auto& cam = s.cameras[0];
  CHECK(cam.intrinsics.width_px == 1200);
  CHECK(cam.intrinsics.cy_px == 338.0);
  CHECK(cam.intrinsics.distortion.k1 == 0.1);
  CHECK(cam.intrinsics.distortion.k3 == 0.001);
  REQUIRE(cam.presets.size() == 2);
  CHECK(cam.presets[0].orientation.pan_deg == 250.0);
  CHECK(cam.presets[1].orientation.tilt_deg == -3.5);
  CHECK(cam.intrinsics_for(cam.presets[1]).fx_px == 2800.0);  // zoom override
  CHECK(cam.intrinsics_for(cam.presets[0]).fx_px == 1423.0);
}

TEST_CASE("optional keys take their documented defaults", "[site_file]") {
  std::string text = replace(kValid, "ground_elevation_m = 1060\n", "");
  text = replace(text, "[terrain]\nrefraction_k = 0.13\nmax_range_m = 40000\n", "");
  const SiteConfig s = parse_site_text(text, "site.toml");
  CHECK_FALSE(s.ground_elevation_m.has_value());
  CHECK(s.refraction_k == 0.13);
  CHECK(s.max_range_m == 40000.0);
  CHECK(s.cameras[0].presets[1].orientation.roll_deg == 0.0);
}

TEST_CASE("invalid TOML names the file and line", "[site_file]") {
  const std::string e = error_of(replace(kValid, "mast_height_m = 12.0", "mast_height_m = = 12"));
  CHECK_THAT(e, Catch::StartsWith("site.toml:6:") && Catch::Contains("invalid TOML"));
}

TEST_CASE("a missing key names the table, the key and the line", "[site_file]") {
  const std::string e = error_of(replace(kValid, "mast_height_m = 12.0\n", ""));
  CHECK_THAT(e, Catch::StartsWith("site.toml:1:") && Catch::Contains("'mast_height_m'"));
  const std::string f = error_of(replace(kValid, "tilt_deg = -3.5\n", ""));
  CHECK_THAT(f, Catch::Contains("cameras[0].presets[1]") && Catch::Contains("'tilt_deg'"));
}

TEST_CASE("tilt outside +-90 degrees is refused with its line", "[site_file]") {
  const std::string e = error_of(replace(kValid, "tilt_deg = -2.0", "tilt_deg = -120.0"));
  CHECK_THAT(e, Catch::StartsWith("site.toml:25:") &&
                    Catch::Contains("cameras[0].presets[0].tilt_deg = -120 is outside [-90, 90]"));
}

TEST_CASE("wrong types, unknown keys and duplicates are refused", "[site_file]") {
  CHECK_THAT(error_of(replace(kValid, "width_px = 1200", "width_px = \"wide\"")),
             Catch::StartsWith("site.toml:14:") && Catch::Contains("width_px must be an integer"));
  CHECK_THAT(error_of(replace(kValid, "roll_deg = 0.0", "rol_deg = 0.0")),
             Catch::StartsWith("site.toml:26:") && Catch::Contains("unknown key 'rol_deg'"));
  CHECK_THAT(error_of(replace(kValid, "id = \"p02\"", "id = \"p01\"")),
             Catch::Contains("'p01' appears twice"));
  CHECK_THAT(
      error_of(replace(kValid, "distortion = [0.1, -0.01, 0.0, 0.0, 0.001]", "distortion = [0.1]")),
      Catch::StartsWith("site.toml:20:") && Catch::Contains("[k1, k2, p1, p2, k3]"));
  CHECK_THAT(error_of(replace(kValid, "lat_deg = 47.5065", "lat_deg = 97.5")),
             Catch::StartsWith("site.toml:3:") &&
                 Catch::Contains("site.lat_deg = 97.5 is outside [-90, 90]"));
}

TEST_CASE("a file without cameras or site is refused", "[site_file]") {
  CHECK_THAT(error_of("[site]\nid=\"x\"\nlat_deg=1\nlon_deg=2\nmast_height_m=3\n"),
             Catch::Contains("[[cameras]]"));
  CHECK_THAT(error_of("[[cameras]]\nid=\"c\"\n"), Catch::Contains("no [site] table"));
  CHECK_THROWS_WITH(parse_site_file("/nonexistent/site.toml"), Catch::Contains("cannot open"));
}
