// vigil: the central host's command line. Thin: parses arguments and calls vigil::host.
#include <CLI/CLI.hpp>
#include <iostream>

#include "vigil/host/commands.hpp"

int main(int argc, char** argv) {
  using namespace vigil::host;
  CLI::App app{"vigil - central-host tools of the Vigil wildfire smoke detection system"};
  app.require_subcommand(1);

  auto* terrain = app.add_subcommand("terrain", "synthetic terrain")->require_subcommand(1);
  TerrainGenerateArgs gen;
  auto* generate = terrain->add_subcommand(
      "generate",
      "write a deterministic synthetic DEM (GeoTIFF), its water mask and a matching site file");
  generate
      ->add_option("--out", gen.out_path,
                   "DEM GeoTIFF to write (DEM.water.tif and DEM.site.toml beside it)")
      ->required();
  generate->add_option("--seed", gen.seed, "random seed (same seed, same terrain)")
      ->capture_default_str();
  generate->add_option("--size", gen.size_posts, "posts along each side")
      ->check(CLI::Range(64, 8000))
      ->capture_default_str();
  generate->add_option("--spacing", gen.spacing_m, "post spacing in metres")
      ->check(CLI::Range(5.0, 500.0))
      ->capture_default_str();

  auto* maps = app.add_subcommand("maps", "per-preset maps")->require_subcommand(1);
  MapsBuildArgs build;
  auto* b = maps->add_subcommand(
      "build", "ray-cast every pixel of every preset against the DEM and store the maps");
  b->add_option("--site", build.site_path, "site file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  b->add_option("--dem", build.dem_paths, "DEM raster (repeat for several tiles, first wins)")
      ->required();
  b->add_option("--out", build.db_path, "map store (SQLite) to create or update")->required();
  b->add_option("--preset", build.preset_id, "build only this preset");
  b->add_option("--water", build.water_path,
                "water raster (non-zero = water); overrides the site file");
  b->add_flag("--dense-reference", build.dense_reference,
              "use the dense reference ray march (slow)");

  MapsQueryArgs query;
  auto* q = maps->add_subcommand("query", "print what one pixel of a preset sees, as JSON");
  q->add_option("--db", query.db_path, "map store")->required()->check(CLI::ExistingFile);
  q->add_option("--camera", query.camera_id, "camera id")->required();
  q->add_option("--preset", query.preset_id, "preset id")->required();
  std::string pixel;
  q->add_option("--pixel", pixel, "pixel as U,V (column, row from the top-left)")->required();

  MapsExportArgs exp;
  auto* e = maps->add_subcommand("export",
                                 "write one layer of a preset as a PNG preview or a float GeoTIFF");
  e->add_option("--db", exp.db_path, "map store")->required()->check(CLI::ExistingFile);
  e->add_option("--camera", exp.camera_id, "camera id")->required();
  e->add_option("--preset", exp.preset_id, "preset id")->required();
  e->add_option("--layer", exp.layer, "distance|coverage|class|lat|lon|elevation|fri")->required();
  e->add_option("--out", exp.out_path, "output .png or .tif")->required();

  auto* risk = app.add_subcommand("risk", "fire weather and fire risk")->require_subcommand(1);
  RiskFwiArgs fwi;
  auto* f = risk->add_subcommand(
      "fwi", "the Canadian FWI System over daily noon weather (CSV in, CSV out)");
  f->add_option("--weather", fwi.weather_path,
                "daily weather CSV: yr, mon, day, temp, rh, ws, prec [, lat, long]")
      ->required()
      ->check(CLI::ExistingFile);
  f->add_option("--lat", fwi.lat_deg,
                "latitude for the day-length tables (default: the file's lat, else 55)")
      ->check(CLI::Range(-90.0, 90.0));
  f->add_option("--constants", fwi.constants, "cffdrs (default) or vanwagner")
      ->capture_default_str();
  f->add_option("--ffmc0", fwi.ffmc0, "start-up FFMC")->capture_default_str();
  f->add_option("--dmc0", fwi.dmc0, "start-up DMC")->capture_default_str();
  f->add_option("--dc0", fwi.dc0, "start-up DC")->capture_default_str();
  f->add_option("--out", fwi.out_path, "output CSV (default: standard output)");

  RiskBuildArgs risk_args;
  auto add_risk_options = [&](CLI::App* cmd) {
    cmd->add_option("--db", risk_args.db_path, "map store with the presets' geometry")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--layers", risk_args.layers_path, "fire-risk layers file (TOML)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--weather", risk_args.weather_path, "daily weather CSV; its last day is today")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--constants", risk_args.constants,
                    "FWI constants: cffdrs (default) or vanwagner");
  };
  auto* rb = risk->add_subcommand(
      "build", "compute the static fire risk index and every preset's FRI layer");
  add_risk_options(rb);
  auto* ru = risk->add_subcommand(
      "update", "the twice-a-day refresh: new weather on the stored static index");
  add_risk_options(ru);

  auto* dataset =
      app.add_subcommand("dataset", "sequences with ground truth")->require_subcommand(1);
  DatasetImportArgs import_args;
  auto* di =
      dataset->add_subcommand("import", "turn a folder of frames (and masks) into a dataset");
  di->add_option("--frames", import_args.frames_dir, "folder of frames, in file-name order")
      ->required()
      ->check(CLI::ExistingDirectory);
  di->add_option("--masks", import_args.masks_dir,
                 "folder of masks, matched to frames by file stem")
      ->check(CLI::ExistingDirectory);
  di->add_option("--smoke-value", import_args.smoke_value,
                 "which mask value marks smoke: black or white")
      ->capture_default_str();
  di->add_option("--fps", import_args.fps, "frames per second")
      ->required()
      ->check(CLI::PositiveNumber);
  di->add_option("--out", import_args.out_dir, "dataset directory to write")->required();

  EvalArgs eval_args;
  auto* ev =
      app.add_subcommand("eval", "run detectors over datasets and report the paper's measures");
  ev->add_option("--dataset", eval_args.dataset_dirs, "a sequence or a suite directory (repeat)")
      ->required();
  ev->add_option("--maps", eval_args.maps_db, "map store for the adaptive variants");
  ev->add_option("--method", eval_args.method, "m1|m2|m3|all|floor")->capture_default_str();
  ev->add_option("--variant", eval_args.variant, "standard|adaptive|both")->capture_default_str();
  ev->add_option("--out", eval_args.out_dir, "report directory")->required();
  ev->add_option("--set", eval_args.overrides,
                 "NAME=VALUE: a method parameter, for both variants (repeat)");
  ev->add_option("--adapt", eval_args.adaptation_overrides,
                 "NAME=VALUE: a parameter of the adaptations, for the adaptive variant (repeat)");
  ev->add_option("--adaptations", eval_args.adaptations,
                 "the adaptive variant's adaptations: all, or a comma list of motion_threshold, "
                 "blur, min_area, growth, fri")
      ->capture_default_str();
  ev->add_flag("--ablation", eval_args.ablation,
               "also run the adaptive variant with each adaptation alone");
  ev->add_flag("--stabilise,!--no-stabilise", eval_args.stabilise,
               "mast-shake compensation before every detector, both variants (default on)");
  ev->add_flag("--trace-regions", eval_args.trace_regions,
               "also write every region of every frame with the stages it passed "
               "(<out>/<method>-<variant>/<sequence>/regions.csv)");

  SimArgs sim_args;
  auto* sm =
      app.add_subcommand("sim", "render a scenario of a preset as a dataset with ground truth");
  // Required unless `sim suite` runs (checked below: CLI11 would demand them of the suite too).
  sm->add_option("--site", sim_args.site_path, "site file (required)")->check(CLI::ExistingFile);
  sm->add_option("--dem", sim_args.dem_paths, "DEM raster, repeat for tiles (required)");
  sm->add_option("--scenario", sim_args.scenario_path, "scenario file, TOML (required)")
      ->check(CLI::ExistingFile);
  sm->add_option("--out", sim_args.out_dir, "dataset directory to write (required)");
  sm->add_option("--maps", sim_args.maps_db, "map store to reference from the manifest");

  SimSuiteArgs suite_args;
  auto* ss =
      sm->add_subcommand("suite", "the standard evaluation suite: terrain, maps and ~23 sequences");
  ss->add_option("--out", suite_args.out_dir, "suite directory")->required();
  ss->add_option("--seed", suite_args.seed, "another seed gives another suite of the same shape")
      ->capture_default_str();
  ss->add_option("--sequences", suite_args.sequences, "sequences in all")->capture_default_str();
  ss->add_option("--smoke-sequences", suite_args.smoke_sequences, "of which with smoke")
      ->capture_default_str();
  ss->add_option("--frames", suite_args.frames, "frames per sequence (1 fps)")
      ->capture_default_str();
  ss->add_option("--terrain-size", suite_args.terrain_size_posts, "terrain posts per side")
      ->capture_default_str();
  ss->add_option("--real-site", suite_args.real_site,
                 "also sequences on a real site (e.g. examples/pfaender.toml)")
      ->check(CLI::ExistingFile);
  ss->add_option("--real-dem", suite_args.real_dem, "the real site's DEM (with --real-site)")
      ->check(CLI::ExistingFile);
  ss->add_option("--real-sequences", suite_args.real_sequences, "sequences on the real site")
      ->capture_default_str();
  ss->add_option("--real-smoke-sequences", suite_args.real_smoke_sequences, "of which with smoke")
      ->capture_default_str();
  sm->require_subcommand(0, 1);

  CLI11_PARSE(app, argc, argv);
  try {
    if (generate->parsed()) return terrain_generate(gen, std::cout);
    if (b->parsed()) return maps_build(build, std::cout);
    if (q->parsed()) {
      const auto comma = pixel.find(',');
      try {
        if (comma == std::string::npos) throw std::invalid_argument(pixel);
        std::size_t used_u = 0, used_v = 0;
        query.u = std::stoi(pixel.substr(0, comma), &used_u);
        query.v = std::stoi(pixel.substr(comma + 1), &used_v);
        if (used_u != comma || used_v != pixel.size() - comma - 1)
          throw std::invalid_argument(pixel);
      } catch (const std::logic_error&) {
        std::cerr << "vigil: error: --pixel must be U,V (two integers), not '" << pixel << "'\n";
        return 2;
      }
      return maps_query(query, std::cout);
    }
    if (e->parsed()) return maps_export(exp, std::cout);
    if (f->parsed()) return risk_fwi(fwi, std::cout);
    if (di->parsed()) return dataset_import(import_args, std::cout);
    if (ss->parsed()) {
      if (suite_args.real_site.has_value() != suite_args.real_dem.has_value()) {
        std::cerr << "vigil: error: --real-site and --real-dem go together\n";
        return 2;
      }
      return sim_suite(suite_args, std::cout);
    }
    if (sm->parsed()) {
      if (sim_args.site_path.empty() || sim_args.dem_paths.empty() ||
          sim_args.scenario_path.empty() || sim_args.out_dir.empty()) {
        std::cerr << "vigil: error: sim needs --site, --dem, --scenario and --out (or: vigil sim "
                     "suite --out DIR)\n";
        return 2;
      }
      return simulate(sim_args, std::cout);
    }
    if (ev->parsed()) return evaluate(eval_args, std::cout);
    if (rb->parsed() || ru->parsed()) {
      risk_args.update = ru->parsed();
      return risk_build(risk_args, std::cout);
    }
  } catch (const std::exception& ex) {
    std::cerr << "vigil: error: " << ex.what() << "\n";
    return 1;
  }
  return 2;
}
