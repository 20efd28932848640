// vigil sim and vigil sim suite end to end: scenario errors, the suite's shape, determinism.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace fs = std::filesystem;
using vigil::test::run_command;

namespace {
const std::string kVigil = VIGIL_BINARY;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}
}  // namespace

TEST_CASE("a small suite has the requested shape, and its seed decides its bytes", "[sim][cli]") {
  vigil::test::TempDir dir;
  const std::string args = " --sequences 3 --smoke-sequences 2 --frames 45 --terrain-size 500";
  auto suite = run_command(kVigil + " sim suite --out " + dir.file("a") + args + " --seed 4");
  INFO(suite.output);
  REQUIRE(suite.exit_code == 0);
  int sequences = 0, with_smoke = 0, frames_with_smoke_in_clear = 0;
  for (const auto& entry : fs::directory_iterator(dir.path() / "a")) {
    if (!fs::exists(entry.path() / "manifest.json")) continue;
    ++sequences;
    const auto m = nlohmann::json::parse(std::ifstream(entry.path() / "manifest.json"));
    CHECK(m["schema"] == 1);
    CHECK(m["source"]["maps"] == "../maps.db");
    CHECK(m["frames"].size() == 45);
    int smoke = 0;
    for (const auto& f : m["frames"])
      smoke += f["smoke"].get<bool>();
    const bool clear = m["sequence"].get<std::string>().rfind("clear", 0) == 0;
    if (clear)
      frames_with_smoke_in_clear += smoke;
    else
      with_smoke += smoke > 0;
  }
  CHECK(sequences == 3);
  CHECK(with_smoke == 2);
  CHECK(frames_with_smoke_in_clear == 0);
  CHECK(fs::exists(dir.path() / "a/maps.db"));
  // The suite's maps carry the fire risk layer, so the adaptive variants run from the manifests.
  const auto query = run_command(kVigil + " maps query --db " + dir.file("a/maps.db") +
                                 " --camera cam0 --preset p01 --pixel 600,500");
  CHECK_THAT(query.output, Catch::Contains("\"fri\":"));
  const auto eval = run_command(kVigil + " eval --dataset " + dir.file("a") +
                                " --method m3 --variant both --ablation --set thin_width_px=13 "
                                "--adapt far_thin_box_px=25 --out " +
                                dir.file("r"));
  INFO(eval.output);
  REQUIRE(eval.exit_code == 0);
  const auto summary = nlohmann::json::parse(std::ifstream(dir.path() / "r/summary.json"));
  REQUIRE(summary["runs"].size() == 2 + 5);
  CHECK(summary["runs"][1]["variant"] == "adaptive");
  CHECK(summary["runs"][6]["variant"] == "only-fri");
  // Each run names the detector it used: --set for both variants, --adapt for the adaptive ones.
  const auto& standard = summary["runs"][0]["detector"];
  CHECK(standard["parameters"]["thin_width_px"] == 13);
  CHECK(standard["parameters"]["min_pixels"] > 0);
  CHECK(standard["adaptations"].empty());
  CHECK(standard["adaptation_parameters"].empty());
  const auto& adaptive = summary["runs"][1]["detector"];
  CHECK(adaptive["parameters"]["thin_width_px"] == 13);
  CHECK(adaptive["adaptations"].size() == 5);
  CHECK(adaptive["adaptation_parameters"]["far_thin_box_px"] == 25);
  CHECK(adaptive["adaptation_parameters"]["fri_min"] == 0.2);
  CHECK(summary["runs"][6]["detector"]["adaptations"] == nlohmann::json::array({"fri"}));
  for (const auto& r : summary["runs"])
    CHECK(r["global"]["tp"].get<int>() + r["global"]["fn"].get<int>() +
              r["global"]["tn"].get<int>() + r["global"]["fp"].get<int>() ==
          3 * 45);

  REQUIRE(
      run_command(kVigil + " sim suite --out " + dir.file("b") + args + " --seed 4").exit_code ==
      0);
  REQUIRE(
      run_command(kVigil + " sim suite --out " + dir.file("c") + args + " --seed 5").exit_code ==
      0);
  const fs::path frame = "smoke00/frames/000040.jpg";
  CHECK(read_bytes(dir.path() / "a" / frame) == read_bytes(dir.path() / "b" / frame));
  CHECK(read_bytes(dir.path() / "a" / frame) != read_bytes(dir.path() / "c" / frame));
}

TEST_CASE("the suite adds sequences on the real DEM, with their own maps", "[sim][cli][real]") {
  const std::string dem = vigil::test::shared_data("dem/N47E009.hgt");
  if (dem.empty()) {
    WARN("SKIPPED: ../shared/data/dem/N47E009.hgt is absent; no real-DEM sequences");
    return;
  }
  vigil::test::TempDir dir;
  const auto suite =
      run_command(kVigil + " sim suite --out " + dir.file("s") +
                  " --sequences 1 --smoke-sequences 1 --frames 60 --terrain-size 400 --real-site " +
                  VIGIL_EXAMPLES_DIR + "/pfaender.toml --real-dem " + dem +
                  " --real-sequences 2 --real-smoke-sequences 1");
  INFO(suite.output);
  REQUIRE(suite.exit_code == 0);
  CHECK_THAT(suite.output, Catch::Contains("3 sequences (2 with smoke; 2 on pfaender"));
  const auto m = nlohmann::json::parse(std::ifstream(dir.path() / "s/real-smoke01/manifest.json"));
  CHECK(m["source"]["site"] == "pfaender");
  CHECK(m["source"]["maps"] == "../real-maps.db");
  int smoke = 0;
  for (const auto& f : m["frames"])
    smoke += f["smoke"].get<bool>();
  CHECK(smoke > 0);
  // The real site's maps carry an FRI layer, so the adaptive variants run on it too.
  const auto eval = run_command(kVigil + " eval --dataset " + dir.file("s/real-smoke01") +
                                " --method m2 --variant adaptive --out " + dir.file("r"));
  INFO(eval.output);
  CHECK(eval.exit_code == 0);
  CHECK_THAT(run_command(kVigil + " eval --dataset " + dir.file("s") + " --set bad").output,
             Catch::Contains("--out"));
}

TEST_CASE("bad scenarios name the file, the line and the problem", "[sim][cli]") {
  vigil::test::TempDir dir;
  REQUIRE(
      run_command(kVigil + " terrain generate --size 300 --out " + dir.file("t.tif")).exit_code ==
      0);
  auto sim = [&](const std::string& scenario) {
    std::ofstream(dir.file("s.toml")) << scenario;
    return run_command(kVigil + " sim --site " + dir.file("t.site.toml") + " --dem " +
                       dir.file("t.tif") + " --scenario " + dir.file("s.toml") + " --out " +
                       dir.file("out"));
  };
  const std::string head =
      "[sequence]\nid = \"x\"\ncamera = \"cam0\"\npreset = \"p01\"\nframes = 3\n";
  CHECK_THAT(sim(head + "distractors = [\"fog\"]\n").output,
             Catch::Contains("s.toml:6:") && Catch::Contains("unknown distractor"));
  CHECK_THAT(sim(head + "[[plumes]]\nstart_s = 3\n").output,
             Catch::Contains("lat_deg + lon_deg or bearing_deg + distance_m"));
  CHECK_THAT(
      sim("[sequence]\nid = \"x\"\ncamera = \"cam9\"\npreset = \"p01\"\nframes = 3\n").output,
      Catch::Contains("camera 'cam9' preset 'p01' is not in"));
  const auto ok = sim(head + "[[plumes]]\nbearing_deg = 0\ndistance_m = 3000\n");
  INFO(ok.output);
  CHECK(ok.exit_code == 0);
  CHECK(fs::exists(dir.path() / "out/masks/000002.png"));
  CHECK(run_command(kVigil + " sim --out " + dir.file("x")).exit_code != 0);
}
