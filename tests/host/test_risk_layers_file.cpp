// The fire-risk layers file: documented keys, weights only for the layers named, clear errors.
#include <catch2/catch.hpp>

#include "expect_error.hpp"

#include "vigil/host/risk_layers_file.hpp"
#include "vigil/host/site_file.hpp"

using namespace vigil::host;
using vigil::maps::RiskInput;

namespace {
const std::string kLayers = R"([fuel]
raster = "fuel.tif"
weight = 0.4
[fuel.hazard]
1 = 1.0
7 = 0.0

[roads]
vector = "/data/roads.gpkg"
distance_m = 1500

[weather]
alpha = 0.25
)";

std::string error_of(const std::string& text) {
  return vigil::test::message_of<ConfigError>(
      [&] { parse_risk_layers_text(text, "/site/layers.toml"); });
}
}  // namespace

TEST_CASE("a layers file names its layers, the others weigh nothing", "[risk_layers]") {
  const auto c = parse_risk_layers_text(kLayers, "/site/layers.toml");
  CHECK(c.layers.fuel_raster.value() == "/site/fuel.tif");  // relative to the file
  CHECK(c.layers.roads.value() == "/data/roads.gpkg");
  CHECK(c.layers.fuel_hazard.at(1) == 1.0);
  CHECK(c.layers.fuel_hazard.at(7) == 0.0);
  CHECK(c.layers.model.weights[int(RiskInput::fuel)] == 0.4);
  CHECK(c.layers.model.weights[int(RiskInput::roads)] == 0.15);  // the default weight
  CHECK(c.layers.model.weights[int(RiskInput::slope)] == 0.0);   // no [terrain]
  CHECK(c.layers.model.road_distance_m.x1 == 1500);
  CHECK(c.weather.alpha == 0.25);
  CHECK(c.content_hash.size() == 64);
  CHECK(parse_risk_layers_text(kLayers + "\n", "/site/layers.toml").content_hash != c.content_hash);
}

TEST_CASE("bad layers files name the line and the problem", "[risk_layers]") {
  CHECK_THAT(error_of("[fuel]\nraster = \"f.tif\"\n[fuel.hazard]\npine = 1.0\n"),
             Catch::StartsWith("/site/layers.toml:4:") &&
                 Catch::Contains("fuel class 'pine' must be an integer"));
  CHECK_THAT(error_of("[fuel]\nraster = \"f.tif\"\n[fuel.hazard]\n1 = 1.5\n"),
             Catch::StartsWith("/site/layers.toml:4:") && Catch::Contains("1.5 is outside [0, 1]"));
  CHECK_THAT(error_of("[roads]\nvectr = \"r.shp\"\n"), Catch::Contains("'vector'"));
  CHECK_THAT(error_of("[roads]\nvector = \"r.shp\"\ncolour = 1\n"),
             Catch::Contains("unknown key 'colour'"));
  CHECK_THAT(error_of("[rivers]\nvector = \"r.shp\"\n"), Catch::Contains("unknown table 'rivers'"));
  CHECK_THAT(error_of("[weather]\nalpha = 0.3\n"), Catch::Contains("names no layer"));
  CHECK_THAT(error_of("[fuel]\nraster = \"f.tif\"\n"), Catch::Contains("[fuel.hazard]"));
}
