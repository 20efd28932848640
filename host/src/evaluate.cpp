// vigil dataset import / vigil eval: thin wrappers over vigil::eval.
#include <algorithm>
#include <filesystem>
#include <iomanip>

#include "vigil/eval/runner.hpp"
#include "vigil/host/commands.hpp"
#include "vigil/host/site_file.hpp"

namespace vigil::host {
namespace {

namespace fs = std::filesystem;

// A directory with a manifest is a sequence; otherwise its sub-directories with manifests are.
std::vector<eval::Dataset> load_datasets(const std::vector<std::string>& dirs) {
  std::vector<eval::Dataset> out;
  for (const auto& dir : dirs) {
    if (fs::exists(fs::path(dir) / "manifest.json")) {
      out.push_back(eval::load_dataset(dir));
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
    for (const auto& s : sequences)
      out.push_back(eval::load_dataset(s));
  }
  return out;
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
  // The paper's three methods arrive with issue #5; until then only the trivial frame-difference
  // floor (the harness's fixture) can run, to show what a method must beat.
  static const std::vector<std::string> kMethods = {"m1", "m2", "m3"};
  std::vector<std::string> methods;
  if (args.method == "all")
    methods = {"floor"};
  else if (args.method == "floor")
    methods = {"floor"};
  else if (std::find(kMethods.begin(), kMethods.end(), args.method) != kMethods.end())
    throw ConfigError("method " + args.method +
                      " is not implemented yet (issue #5); available: floor");
  else
    throw ConfigError("--method must be m1, m2, m3, all or floor, not '" + args.method + "'");
  std::vector<std::string> variants;
  if (args.variant == "both")
    variants = {"standard", "adaptive"};
  else if (args.variant == "standard" || args.variant == "adaptive")
    variants = {args.variant};
  else
    throw ConfigError("--variant must be standard, adaptive or both, not '" + args.variant + "'");

  const auto datasets = load_datasets(args.dataset_dirs);
  std::vector<eval::RunOutcome> runs;
  eval::RunOptions options;
  options.report_dir = args.out_dir;
  for (const auto& method : methods)
    for (const auto& variant : variants) {
      if (method == "floor" && variant == "adaptive") continue;  // the floor uses no maps
      runs.push_back(eval::run_evaluation(
          datasets, method, variant,
          [](const eval::Dataset&) { return std::make_unique<detect::FrameDifferenceFloor>(); },
          options));
      const auto m = eval::measures_of(runs.back().global);
      const auto& r = runs.back();
      const double frames = double(std::max<std::size_t>(r.frames, 1));
      out << std::fixed << std::setprecision(3) << method << " " << variant << ": cd " << m.cd
          << " fa " << m.fa << " mcc " << m.mcc << "; " << r.frames << " frames in "
          << std::setprecision(1) << r.total_s << " s wall (" << 1000 * r.total_s / frames
          << " ms/frame, sequences in parallel), detector " << 1000 * r.detector_s / frames
          << " ms/frame of thread time\n";
    }
  eval::write_report(runs, args.out_dir);
  out << "report: " << (fs::path(args.out_dir) / "tables.md").string()
      << ", summary.json, observer_*.png\n";
  return 0;
}

}  // namespace vigil::host
