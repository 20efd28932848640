// The vigil executable end to end on generated terrain, and its errors on bad input.
#include <gdal_priv.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gdal_fixtures.hpp"
#include "test_support.hpp"

using vigil::test::run_command;
using vigil::test::TempDir;

namespace {

const std::string kVigil = VIGIL_BINARY;

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string site_at(double lat, double lon, const std::string& extra = "") {
  return "[site]\nid = \"t\"\nlat_deg = " + std::to_string(lat) +
         "\nlon_deg = " + std::to_string(lon) + "\nmast_height_m = 20\n" + extra +
         "\n[terrain]\nmax_range_m = 3000\n\n[[cameras]]\nid = \"cam0\"\nwidth_px = 120\nheight_px "
         "= 68\n"
         "fx_px = 142.3\nfy_px = 142.3\ncx_px = 60\ncy_px = 34\n\n[[cameras.presets]]\nid = "
         "\"east\"\n"
         "pan_deg = 90\ntilt_deg = -8\n";
}

}  // namespace

TEST_CASE("generate, build, query and export on synthetic terrain", "[cli]") {
  TempDir dir;
  const auto gen =
      run_command(kVigil + " terrain generate --size 400 --seed 3 --out " + dir.file("t.tif"));
  REQUIRE(gen.exit_code == 0);
  const auto build = run_command(kVigil + " maps build --site " + dir.file("t.site.toml") +
                                 " --dem " + dir.file("t.tif") + " --out " + dir.file("maps.db"));
  INFO(build.output);
  REQUIRE(build.exit_code == 0);
  CHECK_THAT(build.output,
             Catch::Contains("cam0/p01: terrain") && Catch::Contains("distance min/median/max"));

  const auto query = run_command(kVigil + " maps query --db " + dir.file("maps.db") +
                                 " --camera cam0 --preset p01 --pixel 600,600");
  REQUIRE(query.exit_code == 0);
  const auto j = nlohmann::json::parse(query.output);
  CHECK(j["camera"] == "cam0");
  CHECK(j["preset"] == "p01");
  CHECK(j["u"] == 600);
  CHECK(j["class"] == "terrain");
  CHECK(j["distance_m"].get<double>() > 10.0);
  CHECK(j["coverage_m2"].get<double>() > 0.0);
  CHECK(j["lat"].get<double>() == Approx(43.4).margin(0.3));

  const auto sky = run_command(kVigil + " maps query --db " + dir.file("maps.db") +
                               " --camera cam0 --preset p01 --pixel 600,0");
  const auto js = nlohmann::json::parse(sky.output);
  CHECK(js["class"] == "sky");
  CHECK(js["distance_m"].is_null());
  CHECK(js["lat"].is_null());

  for (const std::string layer : {"distance", "coverage", "class", "lat", "lon", "elevation"}) {
    REQUIRE(run_command(kVigil + " maps export --db " + dir.file("maps.db") +
                        " --camera cam0 --preset p01 --layer " + layer + " --out " +
                        dir.file(layer + ".png"))
                .exit_code == 0);
  }
  REQUIRE(run_command(kVigil + " maps export --db " + dir.file("maps.db") +
                      " --camera cam0 --preset p01 --layer distance --out " +
                      dir.file("distance.tif"))
              .exit_code == 0);
  GDALAllRegister();
  GDALDataset* tif = GDALDataset::Open(dir.file("distance.tif").c_str(), GDAL_OF_RASTER);
  REQUIRE(tif);
  CHECK(tif->GetRasterXSize() == 1200);
  float value = 0;
  REQUIRE(tif->GetRasterBand(1)->RasterIO(GF_Read, 600, 600, 1, 1, &value, 1, 1, GDT_Float32, 0,
                                          0) == CE_None);
  CHECK(value == Approx(j["distance_m"].get<double>()).epsilon(1e-6));
  GDALClose(tif);
  GDALDataset* png = GDALDataset::Open(dir.file("coverage.png").c_str(), GDAL_OF_RASTER);
  REQUIRE(png);
  CHECK(png->GetRasterYSize() == 676);
  GDALClose(png);
}

TEST_CASE("the same seed gives the same terrain, another seed another", "[cli]") {
  TempDir dir;
  for (const auto& [name, seed] : {std::pair{"a", 5}, std::pair{"b", 5}, std::pair{"c", 6}})
    REQUIRE(run_command(kVigil + " terrain generate --size 128 --seed " + std::to_string(seed) +
                        " --out " + dir.file(std::string(name) + ".tif"))
                .exit_code == 0);
  auto read_all = [&](const std::string& name) {
    GDALAllRegister();
    GDALDataset* d = GDALDataset::Open(dir.file(name).c_str(), GDAL_OF_RASTER);
    std::vector<float> v(128 * 128);
    REQUIRE(d->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, 128, 128, v.data(), 128, 128, GDT_Float32,
                                          0, 0) == CE_None);
    GDALClose(d);
    return v;
  };
  CHECK(read_all("a.tif") == read_all("b.tif"));
  CHECK(read_all("a.tif") != read_all("c.tif"));
}

TEST_CASE("bad input: a clear error and a non-zero exit", "[cli]") {
  TempDir dir;
  vigil::test::write_test_raster(dir.file("dem.tif"), 4326, 14.95, 45.05, 0.0005, 201, 201,
                                 [](double, double) { return 100.0; });
  auto build = [&](const std::string& site_text, const std::string& dem) {
    write_file(dir.file("site.toml"), site_text);
    return run_command(kVigil + " maps build --site " + dir.file("site.toml") + " --dem " + dem +
                       " --out " + dir.file("maps.db"));
  };
  SECTION("invalid TOML") {
    const auto r = build("[site\nid = 1\n", dir.file("dem.tif"));
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Catch::Contains("site.toml:1:") && Catch::Contains("invalid TOML"));
  }
  SECTION("tilt outside +-90") {
    std::string text = site_at(45.0, 15.0);
    text.replace(text.find("tilt_deg = -8"), 13, "tilt_deg = 95");
    const auto r = build(text, dir.file("dem.tif"));
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Catch::Contains("site.toml:22:") &&
                             Catch::Contains("tilt_deg = 95 is outside [-90, 90]"));
  }
  SECTION("a site outside every DEM") {
    const auto r = build(site_at(46.0, 15.0), dir.file("dem.tif"));
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Catch::Contains("outside every DEM") && Catch::Contains("dem.tif"));
  }
  SECTION("an unreadable DEM") {
    write_file(dir.file("broken.tif"), "not a raster");
    const auto r = build(site_at(45.0, 15.0), dir.file("broken.tif"));
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Catch::Contains("broken.tif") && Catch::Contains("cannot read"));
  }
  SECTION("a camera below the DEM surface") {
    const auto r = build(site_at(45.0, 15.0, "ground_elevation_m = 50\n"), dir.file("dem.tif"));
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Catch::Contains("below the DEM surface"));
  }
  SECTION("an unknown preset") {
    write_file(dir.file("site.toml"), site_at(45.0, 15.0));
    const auto r =
        run_command(kVigil + " maps build --site " + dir.file("site.toml") + " --dem " +
                    dir.file("dem.tif") + " --out " + dir.file("maps.db") + " --preset nope");
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Catch::Contains("no preset 'nope'"));
  }
  SECTION("query outside the image, a bad pixel, an unknown preset") {
    REQUIRE(build(site_at(45.0, 15.0), dir.file("dem.tif")).exit_code == 0);
    const std::string q = kVigil + " maps query --db " + dir.file("maps.db") + " --camera cam0 ";
    CHECK_THAT(run_command(q + "--preset east --pixel 500,5").output,
               Catch::Contains("outside the 120x68 image"));
    CHECK(run_command(q + "--preset east --pixel 5x5").exit_code != 0);
    const auto r = run_command(q + "--preset west --pixel 5,5");
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Catch::Contains("no geometry layers"));
  }
}

TEST_CASE("a DEM covering part of the view: those pixels are beyond and counted", "[cli]") {
  TempDir dir;
  // The DEM ends 400 m east of the mast; the preset looks east.
  vigil::test::write_test_raster(dir.file("dem.tif"), 4326, 14.95, 45.05, 0.0005, 111, 201,
                                 [](double, double) { return 100.0; });
  write_file(dir.file("site.toml"), site_at(45.0, 15.0));
  const auto r = run_command(kVigil + " maps build --site " + dir.file("site.toml") + " --dem " +
                             dir.file("dem.tif") + " --out " + dir.file("maps.db"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto pos = r.output.find("beyond ");
  REQUIRE(pos != std::string::npos);
  CHECK(std::stod(r.output.substr(pos + 7)) > 5.0);  // per cent of the image
  const auto max_at = r.output.find("min/median/max");
  REQUIRE(max_at != std::string::npos);
  const std::string numbers = r.output.substr(max_at + 15);
  const double max_m = std::stod(numbers.substr(numbers.rfind('/', numbers.find(" m;")) + 1));
  CHECK(max_m < 420.0);  // no ground point past the end of the DEM
}

TEST_CASE("risk build and update: FRI per preset, geometry untouched, weather matters",
          "[cli][risk]") {
  TempDir dir;
  const std::string t = dir.file("t");
  REQUIRE(
      run_command(kVigil + " terrain generate --size 400 --seed 2 --out " + t + ".tif").exit_code ==
      0);
  REQUIRE(run_command(kVigil + " maps build --site " + t + ".site.toml --dem " + t + ".tif --out " +
                      dir.file("m.db") + " --preset p02")
              .exit_code == 0);
  const std::string db = " --db " + dir.file("m.db");
  const std::string args = db + " --layers " + t + ".layers.toml --weather ";
  auto geometry_checksums = [&] {
    return run_command("sqlite3 " + dir.file("m.db") +
                       " \"SELECT name, checksum FROM layers l JOIN layer_sets s USING (set_id) "
                       "WHERE kind = "
                       "'geometry' ORDER BY name\"")
        .output;
  };
  const std::string before = geometry_checksums();
  REQUIRE(before.find("distance|") != std::string::npos);

  const auto build = run_command(kVigil + " risk build" + args + t + ".weather.csv");
  INFO(build.output);
  REQUIRE(build.exit_code == 0);
  CHECK_THAT(build.output,
             Catch::Contains("cam0/p02: FRI mean") && Catch::Contains("static fire risk index v1"));
  const std::string pixel = " --camera cam0 --preset p02 --pixel 600,400";
  const auto hot = nlohmann::json::parse(run_command(kVigil + " maps query" + db + pixel).output);
  REQUIRE(hot["fri"].is_number());
  CHECK(hot["fri"].get<double>() > 0.0);
  CHECK(hot["fri_class"].is_string());

  // A cool wet day: only the weather changes; the static index is reused.
  write_file(dir.file("wet.csv"),
             "yr,mon,day,temp,rh,ws,prec\n2026,7,1,14,95,3,25\n2026,7,2,13,98,2,30\n");
  const auto update = run_command(kVigil + " risk update" + args + dir.file("wet.csv"));
  INFO(update.output);
  REQUIRE(update.exit_code == 0);
  CHECK_THAT(update.output, Catch::Contains("reused (layers unchanged)"));
  const auto wet = nlohmann::json::parse(run_command(kVigil + " maps query" + db + pixel).output);
  CHECK(wet["fri"].get<double>() < hot["fri"].get<double>());
  CHECK(geometry_checksums() == before);

  // A bad weather file writes nothing: the FRI stays as it was.
  write_file(dir.file("bad.csv"), "yr,mon,day,temp,rh,ws,prec\n2026,7,1,14,130,3,25\n");
  const auto bad = run_command(kVigil + " risk update" + args + dir.file("bad.csv"));
  CHECK(bad.exit_code != 0);
  CHECK_THAT(bad.output, Catch::Contains("bad.csv:2: column 'rh': 130 is outside [0, 100]"));
  const auto after = nlohmann::json::parse(run_command(kVigil + " maps query" + db + pixel).output);
  CHECK(after["fri"] == wet["fri"]);
  REQUIRE(run_command(kVigil + " maps export" + db +
                      " --camera cam0 --preset p02 --layer fri --out " + dir.file("fri.png"))
              .exit_code == 0);
}
