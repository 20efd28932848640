// vigil dataset import / vigil eval: thin wrappers over vigil::eval and vigil::detect.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>

#include "vigil/detect/methods.hpp"
#include "vigil/eval/runner.hpp"
#include "vigil/eval/scene_maps.hpp"
#include "vigil/host/commands.hpp"
#include "vigil/host/site_file.hpp"

namespace vigil::host {
namespace {

namespace fs = std::filesystem;

// A directory as an absolute path without a trailing separator.
fs::path normal_dir(const std::string& dir) {
  const fs::path p = fs::absolute(dir).lexically_normal();
  return p.has_filename() ? p : p.parent_path();
}

// Sequence ids name the report's folders, so they must be unique. Suites rendered with other
// seeds reuse the ids (smoke00, ...): when ids repeat, every sequence is qualified by the name
// of the --dataset directory it came from; what still repeats is an error.
void make_ids_unique(std::vector<eval::Dataset>& datasets, const std::vector<fs::path>& suite) {
  // The first pair of sequences with one id, if any.
  const auto repeat = [&]() -> std::optional<std::pair<std::size_t, std::size_t>> {
    std::map<std::string, std::size_t> seen;
    for (std::size_t k = 0; k < datasets.size(); ++k) {
      const auto [it, fresh] = seen.emplace(datasets[k].sequence_id, k);
      if (!fresh) return std::pair{it->second, k};
    }
    return std::nullopt;
  };
  if (!repeat()) return;
  for (std::size_t k = 0; k < datasets.size(); ++k)
    datasets[k].sequence_id = suite[k].filename().string() + "/" + datasets[k].sequence_id;
  if (const auto both = repeat())
    throw ConfigError(datasets[both->second].manifest_path().string() + ": sequence '" +
                      datasets[both->second].sequence_id + "' is also " +
                      datasets[both->first].manifest_path().string() +
                      "; pooled suites need directories of different names");
}

// A directory with a manifest is a sequence; otherwise its sub-directories with manifests are.
std::vector<eval::Dataset> load_datasets(const std::vector<std::string>& dirs) {
  std::vector<eval::Dataset> out;
  std::vector<fs::path> suite;  // the suite directory of each sequence
  for (const auto& dir : dirs) {
    if (fs::exists(fs::path(dir) / "manifest.json")) {
      out.push_back(eval::load_dataset(dir));
      suite.push_back(normal_dir(dir).parent_path());
      continue;
    }
    std::vector<fs::path> sequences;
    if (fs::is_directory(dir))
      for (const auto& entry : fs::directory_iterator(dir))
        if (entry.is_directory() && fs::exists(entry.path() / "manifest.json"))
          sequences.push_back(entry.path());
    if (sequences.empty())
      throw ConfigError(dir + ": neither a sequence (manifest.json) nor a suite of sequences");
    std::sort(sequences.begin(), sequences.end());
    for (const auto& s : sequences) {
      out.push_back(eval::load_dataset(s));
      suite.push_back(normal_dir(dir));
    }
  }
  make_ids_unique(out, suite);
  return out;
}

const char* const kAdaptationNames[] = {"motion_threshold", "blur", "min_area", "growth", "fri"};

bool* switch_of(detect::AdaptationSwitches& s, const std::string& name) {
  bool* all[] = {&s.motion_threshold, &s.blur, &s.min_area, &s.growth, &s.fri};
  for (std::size_t k = 0; k < std::size(kAdaptationNames); ++k)
    if (name == kAdaptationNames[k]) return all[k];
  throw ConfigError("--adaptations: unknown adaptation '" + name +
                    "'; known: motion_threshold, blur, min_area, growth, fri");
}

detect::AdaptationSwitches parse_adaptations(const std::string& list) {
  if (list == "all") return {};
  detect::AdaptationSwitches s = detect::AdaptationSwitches::none();
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');)
    *switch_of(s, name) = true;
  return s;
}

// NAME=NUMBER items of the option named `option` (--set, --adapt).
std::map<std::string, double> parse_overrides(const std::vector<std::string>& items,
                                              const std::string& option) {
  std::map<std::string, double> out;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    std::size_t used = 0;
    double value = 0;
    try {
      if (eq != std::string::npos) value = std::stod(item.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (eq == std::string::npos || eq == 0 || used == 0 || used != item.size() - eq - 1)
      throw ConfigError(option + " must be NAME=NUMBER, not '" + item + "'");
    out[item.substr(0, eq)] = value;
  }
  return out;
}

// The maps of every sequence's preset, loaded once (the detectors share them read-only). The
// --maps store overrides the manifests'; sequences without a source get none.
using MapsCache = std::map<std::string, detect::SceneMaps>;
std::string maps_key(const eval::Dataset& d, const std::optional<std::string>& maps_db) {
  if (!d.source) return {};
  fs::path db;
  if (maps_db)
    db = *maps_db;
  else if (d.source->maps_db)
    db = d.path_of(*d.source->maps_db);
  else
    return {};
  return fs::weakly_canonical(db).string() + "|" + d.source->camera + "|" + d.source->preset;
}

MapsCache load_maps(const std::vector<eval::Dataset>& datasets,
                    const std::optional<std::string>& maps_db) {
  MapsCache cache;
  for (const auto& d : datasets) {
    const std::string key = maps_key(d, maps_db);
    if (key.empty() || cache.count(key)) continue;
    const auto bar = key.find('|');
    cache[key] = eval::load_scene_maps(key.substr(0, bar), d.source->camera, d.source->preset);
  }
  return cache;
}

struct RunSpec {
  std::string method, variant;  // labels in the report
  detect::DetectorConfig config;
  bool floor = false;
};

// What the report says of the detector a run used (RunOutcome::method_parameters and the rest).
void describe_detector(const RunSpec& spec, eval::RunOutcome& run) {
  if (spec.floor) return;
  run.method_parameters = detect::method_parameters(spec.config.method, spec.config.overrides);
  if (spec.config.variant != detect::Variant::adaptive) return;
  detect::AdaptationSwitches on = spec.config.adaptations;
  for (const char* name : kAdaptationNames)
    if (*switch_of(on, name)) run.adaptations.emplace_back(name);
  detect::AdaptationParams params = spec.config.adaptation_params;
  run.adaptation_parameters = params.table().values();
}

}  // namespace

int dataset_import(const DatasetImportArgs& args, std::ostream& out) {
  if (args.smoke_value != "black" && args.smoke_value != "white")
    throw ConfigError("--smoke-value must be black or white, not '" + args.smoke_value + "'");
  eval::ImportOptions o;
  o.frames_dir = args.frames_dir;
  if (args.masks_dir) o.masks_dir = *args.masks_dir;
  o.smoke_is_black = args.smoke_value == "black";
  o.fps = args.fps;
  o.out_dir = args.out_dir;
  const eval::Dataset d = eval::import_dataset(o);
  const auto smoke =
      std::count_if(d.frames.begin(), d.frames.end(), [](const auto& f) { return f.smoke; });
  out << "dataset " << d.sequence_id << ": " << d.frames.size() << " frames at " << d.fps
      << " fps, " << smoke << " with smoke, manifest " << d.manifest_path().string() << "\n";
  return 0;
}

int evaluate(const EvalArgs& args, std::ostream& out) {
  std::vector<std::string> methods;
  if (args.method == "all")
    methods = {"m1", "m2", "m3"};
  else if (args.method == "m1" || args.method == "m2" || args.method == "m3" ||
           args.method == "floor")
    methods = {args.method};
  else
    throw ConfigError("--method must be m1, m2, m3, all or floor, not '" + args.method + "'");
  std::vector<std::string> variants;
  if (args.variant == "both")
    variants = {"standard", "adaptive"};
  else if (args.variant == "standard" || args.variant == "adaptive")
    variants = {args.variant};
  else
    throw ConfigError("--variant must be standard, adaptive or both, not '" + args.variant + "'");
  const auto overrides = parse_overrides(args.overrides, "--set");
  const auto adaptations = parse_adaptations(args.adaptations);
  detect::AdaptationParams adaptation_params;
  try {
    adaptation_params.table().apply(parse_overrides(args.adaptation_overrides, "--adapt"));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("--adapt: ") + e.what());
  }

  std::vector<RunSpec> specs;
  for (const auto& method : methods) {
    if (method == "floor") {
      specs.push_back({"floor", "standard", {}, true});  // the harness's fixture, no maps
      continue;
    }
    // A run of this method under a report label, with what every run shares.
    const auto spec_of = [&](const std::string& label, detect::Variant variant,
                             detect::AdaptationSwitches on) {
      RunSpec spec{method, label, {}, false};
      spec.config.method = detect::parse_method(method);
      spec.config.variant = variant;
      spec.config.adaptations = on;
      spec.config.adaptation_params = adaptation_params;
      spec.config.overrides = overrides;
      spec.config.stabiliser.enabled = args.stabilise;
      return spec;
    };
    for (const auto& variant : variants)
      specs.push_back(spec_of(variant, detect::parse_variant(variant), adaptations));
    if (args.ablation)
      for (const char* name : kAdaptationNames) {
        detect::AdaptationSwitches alone = detect::AdaptationSwitches::none();
        *switch_of(alone, name) = true;
        specs.push_back(spec_of(std::string("only-") + name, detect::Variant::adaptive, alone));
      }
  }
  // Unknown parameter names fail here, before any frame is read.
  for (const auto& spec : specs)
    if (!spec.floor)
      detect::make_detector(
          {spec.config.method, detect::Variant::standard, {}, {}, spec.config.overrides, {}}, {});

  const auto datasets = load_datasets(args.dataset_dirs);
  const MapsCache maps = load_maps(datasets, args.maps_db);
  // An adaptive run without maps stops before any frame is read, naming the sequence.
  const bool any_adaptive = std::any_of(specs.begin(), specs.end(), [](const RunSpec& s) {
    return !s.floor && s.config.variant == detect::Variant::adaptive;
  });
  for (const auto& d : datasets)
    if (any_adaptive && maps_key(d, args.maps_db).empty())
      throw ConfigError(d.manifest_path().string() +
                        ": the sequence names no maps (source.maps) and no --maps was given; "
                        "the adaptive variant needs the preset's maps (run --variant standard)");
  std::vector<eval::RunOutcome> runs;
  eval::RunOptions options;
  options.report_dir = args.out_dir;
  options.region_trace = args.trace_regions;
  for (const auto& spec : specs) {
    const eval::DetectorFactory factory =
        [&](const eval::Dataset& d) -> std::unique_ptr<detect::Detector> {
      if (spec.floor) return std::make_unique<detect::FrameDifferenceFloor>();
      const std::string key = maps_key(d, args.maps_db);
      const auto found = maps.find(key);
      try {
        return detect::make_detector(spec.config,
                                     found == maps.end() ? detect::SceneMaps{} : found->second);
      } catch (const std::invalid_argument& e) {
        throw ConfigError(d.manifest_path().string() + ": " + e.what());
      }
    };
    runs.push_back(eval::run_evaluation(datasets, spec.method, spec.variant, factory, options));
    describe_detector(spec, runs.back());
    const auto m = eval::measures_of(runs.back().global);
    const auto& r = runs.back();
    const double frames = double(std::max<std::size_t>(r.frames, 1));
    std::size_t detected = 0, with_smoke = 0;
    for (const auto& s : r.sequences) {
      with_smoke += s.smoke;
      detected += s.detected;
    }
    out << std::fixed << std::setprecision(3) << spec.method << " " << spec.variant << ": cd "
        << m.cd << " fa " << m.fa << " mcc " << m.mcc << ", " << detected << "/" << with_smoke
        << " smoke sequences; " << r.frames << " frames in " << std::setprecision(1) << r.total_s
        << " s wall (" << 1000 * r.total_s / frames
        << " ms/frame, sequences in parallel), detector " << 1000 * r.detector_s / frames
        << " ms/frame of thread time\n";
  }
  eval::write_report(runs, args.out_dir);
  out << "report: " << (fs::path(args.out_dir) / "tables.md").string()
      << ", summary.json, observer_*.png\n";
  return 0;
}

}  // namespace vigil::host
