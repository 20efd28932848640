#pragma once
// The host CLI's commands as library functions: main() only parses arguments and calls these.
// Each returns the process exit code and throws on bad input (reported by main).

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace vigil::host {

struct TerrainGenerateArgs {
  std::string out_path;
  std::uint64_t seed = 1;
  int size_posts = 2000;
  double spacing_m = 30.0;
};
int terrain_generate(const TerrainGenerateArgs& args, std::ostream& out);

struct MapsBuildArgs {
  std::string site_path;
  std::vector<std::string> dem_paths;
  std::string db_path;
  std::optional<std::string> preset_id;
  std::optional<std::string> water_path;  // overrides [terrain] water_raster
  bool dense_reference = false;           // use the dense ray march (slow; for comparison)
  bool progress = true;                   // a progress bar when stderr is a terminal
};
int maps_build(const MapsBuildArgs& args, std::ostream& out);

struct MapsQueryArgs {
  std::string db_path, camera_id, preset_id;
  int u = 0, v = 0;
};
int maps_query(const MapsQueryArgs& args, std::ostream& out);

struct MapsExportArgs {
  std::string db_path, camera_id, preset_id, layer, out_path;
};
int maps_export(const MapsExportArgs& args, std::ostream& out);

struct RiskFwiArgs {
  std::string weather_path;
  std::optional<double> lat_deg;
  std::string constants = "cffdrs";  // or "vanwagner"
  double ffmc0 = 85.0, dmc0 = 6.0, dc0 = 15.0;
  std::optional<std::string> out_path;  // stdout when absent
};
int risk_fwi(const RiskFwiArgs& args, std::ostream& out);

struct RiskBuildArgs {
  std::string db_path, layers_path, weather_path;
  std::string constants = "cffdrs";
  // false: `risk build`, the static index is computed from the GIS layers; true: `risk update`,
  // the stored static index is reused when the layers file and its inputs are unchanged.
  bool update = false;
};
int risk_build(const RiskBuildArgs& args, std::ostream& out);

struct DatasetImportArgs {
  std::string frames_dir;
  std::optional<std::string> masks_dir;
  std::string smoke_value = "white";  // which mask value marks smoke: black or white
  double fps = 1.0;
  std::string out_dir;
};
int dataset_import(const DatasetImportArgs& args, std::ostream& out);

struct EvalArgs {
  std::vector<std::string> dataset_dirs;  // sequences, or suites of sequences (sub-directories)
  std::optional<std::string> maps_db;
  std::string method = "all";
  std::string variant = "both";
  std::string out_dir;
  std::vector<std::string> overrides;  // NAME=VALUE, a method's base parameter (both variants)
  // NAME=VALUE, a parameter of the adaptations (detect::AdaptationParams; adaptive variant only).
  std::vector<std::string> adaptation_overrides;
  // Which adaptations the adaptive variant applies: "all", or a comma list of motion_threshold,
  // blur, min_area, growth, fri.
  std::string adaptations = "all";
  bool ablation = false;       // also run the adaptive variant with each adaptation alone
  bool stabilise = true;       // mast-shake compensation before every detector (both variants)
  bool trace_regions = false;  // also write every region of every frame (regions.csv)
};
int evaluate(const EvalArgs& args, std::ostream& out);

struct SimArgs {
  std::string site_path;
  std::vector<std::string> dem_paths;
  std::string scenario_path;
  std::string out_dir;
  std::optional<std::string> maps_db;  // recorded in the manifest for `vigil eval`
};
int simulate(const SimArgs& args, std::ostream& out);

struct SimSuiteArgs {
  std::string out_dir;
  std::uint64_t seed = 1;
  int sequences = 23;        // shaped like the paper's database (§6): 23 sequences,
  int smoke_sequences = 16;  // 16 with smoke,
  int frames = 130;          // about 3000 frames at 1 fps
  int terrain_size_posts = 2000;
  // Sequences on a real DEM as well (the shared SRTM tile with examples/pfaender.toml), with
  // their own map store real-maps.db.
  std::optional<std::string> real_site, real_dem;
  int real_sequences = 4, real_smoke_sequences = 3;
};
int sim_suite(const SimSuiteArgs& args, std::ostream& out);

}  // namespace vigil::host
