// Reports of an evaluation: summary.json, the paper's Tables 1 and 2, observer quality graphs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <string>

#include "vigil/eval/runner.hpp"

namespace vigil::eval {
namespace {

using nlohmann::json;

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

// {name: value, ...}: an object, empty for none.
json named_values(const std::vector<std::pair<std::string, double>>& values) {
  json out = json::object();
  for (const auto& [name, value] : values)
    out[name] = value;
  return out;
}

json optional_json(const auto& v) {
  return v ? json(*v) : json(nullptr);
}

// Distance bands of the plume sources for Table 1 by distance, m (our choice: the paper's
// detectors were designed for < 2 km (Method 1) and reached 4.3-9.2 km, Table 1).
constexpr double kBandEdges_m[] = {0, 2000, 5000, 10000, INFINITY};
constexpr std::size_t kBands = std::size(kBandEdges_m) - 1;

std::string band_name(std::size_t band) {
  const auto km = [](double m) { return std::to_string(int(m / 1000)); };
  if (band == kBands) return "unknown";
  if (!std::isfinite(kBandEdges_m[band + 1])) return ">= " + km(kBandEdges_m[band]) + " km";
  return km(kBandEdges_m[band]) + "-" + km(kBandEdges_m[band + 1]) + " km";
}

// The band of edges[band] <= value < edges[band + 1]; the last band (one past the edges' bands)
// for an unknown value.
template <std::size_t N>
std::size_t band_of(const std::optional<double>& value, const double (&edges)[N]) {
  if (!value) return N - 1;
  std::size_t band = 0;
  while (band + 2 < N && *value >= edges[band + 1])
    ++band;
  return band;
}

// Table 1 and cd per band of source distance: how far each method reaches.
json bands_json(const RunOutcome& r) {
  struct Tally {
    std::size_t sequences = 0, detected = 0, smoke_frames = 0, detected_frames = 0;
  };
  std::vector<Tally> tally(kBands + 1);
  for (const auto& s : r.sequences) {
    if (!s.smoke) continue;
    Tally& t = tally[band_of(s.source_distance_m, kBandEdges_m)];
    ++t.sequences;
    t.detected += s.detected;
    t.smoke_frames += s.smoke_frames;
    t.detected_frames += s.detected_frames;
  }
  json out = json::array();
  for (std::size_t band = 0; band <= kBands; ++band) {
    const Tally& t = tally[band];
    if (t.sequences == 0) continue;
    out.push_back(
        {{"band", band_name(band)},
         {"sequences", t.sequences},
         {"detected", t.detected},
         {"smoke_frames", t.smoke_frames},
         {"detected_frames", t.detected_frames},
         {"cd", double(t.detected_frames) / double(std::max<std::size_t>(t.smoke_frames, 1))}});
  }
  return out;
}

// Bands of the smoke's peak apparent contrast (FrameEntry::smoke_contrast): the thresholds at
// which an observer is taken to see a dark object against the horizon, 0.02 (Koschmieder's, from
// which the simulator's beta = 3.912 / V comes) and 0.05 (the WMO's, for the meteorological
// optical range, WMO-No. 8), then our choice.
constexpr double kContrastEdges[] = {0, 0.02, 0.05, 0.1, 0.2, INFINITY};
constexpr std::size_t kContrastBands = std::size(kContrastEdges) - 1;
// Smoke an observer sees: from the WMO's threshold on (the paper's ground truth was drawn by
// observers, §6).
constexpr double kObserverContrast = 0.05;

// cd per band of the smoke's apparent contrast, frame by frame, and cd over the smoke frames an
// observer sees (null when no frame's contrast is known).
json contrast_json(const RunOutcome& r) {
  std::vector<std::size_t> frames(kContrastBands + 1), detected(kContrastBands + 1);
  for (const auto& s : r.sequences)
    for (const auto& f : s.frames) {
      if (!f.gt_smoke) continue;
      const std::size_t band = band_of(f.smoke_contrast, kContrastEdges);
      ++frames[band];
      detected[band] += f.overlap;
    }
  const auto cd = [](std::size_t hits, std::size_t n) { return double(hits) / double(n); };
  json bands = json::array();
  std::size_t seen = 0, seen_detected = 0;
  for (std::size_t band = 0; band <= kContrastBands; ++band) {
    if (frames[band] == 0) continue;
    const bool known = band < kContrastBands;
    if (known && kContrastEdges[band] >= kObserverContrast) {
      seen += frames[band];
      seen_detected += detected[band];
    }
    bands.push_back({{"contrast_min", known ? json(kContrastEdges[band]) : json(nullptr)},
                     {"contrast_max", known && std::isfinite(kContrastEdges[band + 1])
                                          ? json(kContrastEdges[band + 1])
                                          : json(nullptr)},
                     {"smoke_frames", frames[band]},
                     {"detected_frames", detected[band]},
                     {"cd", cd(detected[band], frames[band])}});
  }
  json observer = nullptr;
  if (frames[kContrastBands] < std::accumulate(frames.begin(), frames.end(), std::size_t(0)))
    observer = {{"contrast_min", kObserverContrast},
                {"smoke_frames", seen},
                {"detected_frames", seen_detected},
                {"cd", seen ? json(cd(seen_detected, seen)) : json(nullptr)}};
  return {{"bands", bands}, {"seen_by_observer", observer}};
}

// An alarm placed within this share of the source's distance sends a crew to the right slope
// (our choice: at 5 km, +-1.25 km along the bearing).
constexpr double kPlacementTolerance = 0.25;

// How far the alarms' ground points lie from the plumes' sources, relative to the source's
// distance: the median and the share within kPlacementTolerance.
json placement_json(const RunOutcome& r) {
  std::vector<double> errors;
  for (const auto& s : r.sequences)
    errors.insert(errors.end(), s.placement_errors.begin(), s.placement_errors.end());
  if (errors.empty())
    return {
        {"alarm_regions", 0}, {"median_relative_error", nullptr}, {"within_25_percent", nullptr}};
  const auto mid = errors.begin() + std::ptrdiff_t(errors.size() / 2);
  std::nth_element(errors.begin(), mid, errors.end());
  const double median = *mid;
  const auto within = std::count_if(errors.begin(), errors.end(),
                                    [](double e) { return e <= kPlacementTolerance; });
  return {{"alarm_regions", errors.size()},
          {"median_relative_error", median},
          {"within_25_percent", double(within) / double(errors.size())}};
}

json shake_json(const ShakeOutcome& s) {
  return {{"frames", s.frames},
          {"compensated_frames", s.compensated_frames},
          {"frames_off", s.frames_off},
          {"mean_residual_px", s.frames ? s.residual_sum_px / double(s.frames) : 0.0}};
}

// The mast-shake compensation against the true shake (where the frames carry it), over the
// sequences whose camera shook and over those whose camera held still: a compensation that
// warps a still frame moves the edges it is there to hold.
json stabiliser_json(const RunOutcome& r) {
  ShakeOutcome shaken, still;
  std::size_t shaken_sequences = 0, still_sequences = 0;
  for (const auto& seq : r.sequences) {
    if (!seq.shake) continue;
    (seq.shake->shaken ? shaken : still) += *seq.shake;
    (seq.shake->shaken ? shaken_sequences : still_sequences) += 1;
  }
  if (shaken_sequences + still_sequences == 0) return nullptr;
  json shaken_json = shake_json(shaken), still_json = shake_json(still);
  shaken_json["sequences"] = shaken_sequences;
  still_json["sequences"] = still_sequences;
  return {{"off_px", kShakeOffPx}, {"shaken", shaken_json}, {"still", still_json}};
}

json run_json(const RunOutcome& r) {
  const Measures g = measures_of(r.global);
  std::size_t with_smoke = 0, detected = 0;
  std::optional<double> farthest;
  json per_sequence = json::array();
  for (const auto& s : r.sequences) {
    with_smoke += s.smoke;
    detected += s.smoke && s.detected;
    if (s.farthest_detected_m) farthest = std::max(farthest.value_or(0.0), *s.farthest_detected_m);
    per_sequence.push_back({{"id", s.id},
                            {"smoke", s.smoke},
                            {"detected", s.detected},
                            {"first_smoke_frame", optional_json(s.first_smoke_frame)},
                            {"first_alarm_frame", optional_json(s.first_alarm_frame)},
                            {"time_to_detection_s", optional_json(s.time_to_detection_s)},
                            {"misplaced_alarm_frames", s.misplaced_alarms},
                            {"source_distance_m", optional_json(s.source_distance_m)},
                            {"smoke_frames", s.smoke_frames},
                            {"detected_frames", s.detected_frames}});
    if (s.shake) {
      per_sequence.back()["stabiliser"] = shake_json(*s.shake);
      per_sequence.back()["stabiliser"]["shaken"] = s.shake->shaken;
    }
  }
  return {{"method", r.method},
          {"variant", r.variant},
          {"global",
           {{"tp", r.global.tp},
            {"tn", r.global.tn},
            {"fp", r.global.fp},
            {"fn", r.global.fn},
            {"cd", g.cd},
            {"cr", g.cr},
            {"fa", g.fa},
            {"md", g.md},
            {"mcc", g.mcc}}},
          {"local",
           {{"cd_mean", mean(r.local_cd)},
            {"fa_mean", mean(r.local_fa)},
            {"mcc_mean", mean(r.local_mcc)}}},
          {"sequences",
           {{"with_smoke", with_smoke},
            {"detected", detected},
            {"missed", with_smoke - detected},
            {"farthest_detected_m", optional_json(farthest)}}},
          {"by_distance", bands_json(r)},
          {"by_contrast", contrast_json(r)},
          {"placement", placement_json(r)},
          {"stabiliser", stabiliser_json(r)},
          {"per_sequence", per_sequence},
          {"detector",
           {{"parameters", named_values(r.method_parameters)},
            {"adaptations", r.adaptations},
            {"adaptation_parameters", named_values(r.adaptation_parameters)}}}};
}

void write_tables(const json& summary, const std::filesystem::path& path) {
  std::ofstream md(path);
  md << "# Evaluation\n\n## Table 1: detection results for all sequences\n\n"
     << "| method | smoke sequences detected | missed smoke sequences | farthest detected smoke "
        "distance (m) |\n"
     << "|---|---|---|---|\n";
  for (const auto& r : summary["runs"]) {
    const auto& s = r["sequences"];
    md << "| " << r["method"].get<std::string>() << " - " << r["variant"].get<std::string>()
       << " | " << s["detected"] << " | " << s["missed"] << " | "
       << (s["farthest_detected_m"].is_null()
               ? std::string("-")
               : std::to_string(int(s["farthest_detected_m"].get<double>())))
       << " |\n";
  }
  md << "\n## Table 2: global measures\n\n| method | cd | cr | fa | md | MCC "
        "|\n|---|---|---|---|---|---|\n";
  char line[256];
  for (const auto& r : summary["runs"]) {
    const auto& g = r["global"];
    std::snprintf(line, sizeof line, "| %s - %s | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
                  r["method"].get<std::string>().c_str(), r["variant"].get<std::string>().c_str(),
                  g["cd"].get<double>(), g["cr"].get<double>(), g["fa"].get<double>(),
                  g["md"].get<double>(), g["mcc"].get<double>());
    md << line;
  }
  md << "\n## Table 1 by source distance\n\n| method | band | smoke sequences | detected | cd "
        "|\n|---|---|---|---|---|\n";
  for (const auto& r : summary["runs"])
    for (const auto& b : r["by_distance"]) {
      std::snprintf(line, sizeof line, "| %s - %s | %s | %zu | %zu | %.3f |\n",
                    r["method"].get<std::string>().c_str(), r["variant"].get<std::string>().c_str(),
                    b["band"].get<std::string>().c_str(), b["sequences"].get<std::size_t>(),
                    b["detected"].get<std::size_t>(), b["cd"].get<double>());
      md << line;
    }
  md << "\n## cd by the smoke's peak apparent contrast\n\nSmoke frames by the contrast of their "
        "smoke (docs/DATASET.md); an observer sees it from 0.05 on (WMO).\n\n| method | contrast "
        "| smoke frames | detected | cd |\n|---|---|---|---|---|\n";
  for (const auto& r : summary["runs"])
    for (const auto& b : r["by_contrast"]["bands"]) {
      const std::string range =
          b["contrast_min"].is_null()
              ? std::string("unknown")
              : b["contrast_min"].dump() + (b["contrast_max"].is_null()
                                                ? std::string(" and more")
                                                : std::string("-") + b["contrast_max"].dump());
      std::snprintf(line, sizeof line, "| %s - %s | %s | %zu | %zu | %.3f |\n",
                    r["method"].get<std::string>().c_str(), r["variant"].get<std::string>().c_str(),
                    range.c_str(), b["smoke_frames"].get<std::size_t>(),
                    b["detected_frames"].get<std::size_t>(), b["cd"].get<double>());
      md << line;
    }
  md << "\n## Where the alarms place the smoke\n\nFor each alarm region on the smoke: its ground "
        "point's distance against the plume source's.\n\n| method | alarm regions | median "
        "relative error | within 25 % |\n|---|---|---|---|\n";
  for (const auto& r : summary["runs"]) {
    const auto& p = r["placement"];
    md << "| " << r["method"].get<std::string>() << " - " << r["variant"].get<std::string>()
       << " | " << p["alarm_regions"] << " | ";
    if (p["median_relative_error"].is_null()) {
      md << "- | - |\n";
      continue;
    }
    std::snprintf(line, sizeof line, "%.3f | %.3f |\n", p["median_relative_error"].get<double>(),
                  p["within_25_percent"].get<double>());
    md << line;
  }
  bool shake_known = false;
  for (const auto& r : summary["runs"])
    shake_known = shake_known || !r["stabiliser"].is_null();
  if (shake_known) {
    md << "\n## Mast-shake compensation against the true shake\n\nFrames whose input to the "
          "detector still lies more than "
       << kShakeOffPx
       << " px from the sequence's first frame after the compensation, and the mean residual, "
          "over the sequences whose camera shook and those whose camera held still.\n\n| method "
          "| shaken sequences | frames off | compensated frames | mean residual (px) | still "
          "sequences | frames off |\n|---|---|---|---|---|---|---|\n";
    for (const auto& r : summary["runs"]) {
      const auto& s = r["stabiliser"];
      if (s.is_null()) continue;
      const auto& a = s["shaken"];
      const auto& b = s["still"];
      std::snprintf(line, sizeof line,
                    "| %s - %s | %zu | %zu of %zu | %zu | %.3f | %zu | %zu of %zu |\n",
                    r["method"].get<std::string>().c_str(), r["variant"].get<std::string>().c_str(),
                    a["sequences"].get<std::size_t>(), a["frames_off"].get<std::size_t>(),
                    a["frames"].get<std::size_t>(), a["compensated_frames"].get<std::size_t>(),
                    a["mean_residual_px"].get<double>(), b["sequences"].get<std::size_t>(),
                    b["frames_off"].get<std::size_t>(), b["frames"].get<std::size_t>());
      md << line;
    }
  }
  md << "\n## Time to first alarm on the smoke (s)\n\n| method | sequence | seconds "
        "|\n|---|---|---|\n";
  for (const auto& r : summary["runs"])
    for (const auto& s : r["per_sequence"])
      if (s["smoke"].get<bool>())
        md << "| " << r["method"].get<std::string>() << " - " << r["variant"].get<std::string>()
           << " | " << s["id"].get<std::string>() << " | "
           << (s["time_to_detection_s"].is_null() ? std::string("missed")
                                                  : s["time_to_detection_s"].dump())
           << " |\n";
}

// Observer quality graph (§6): per-image values of one local measure sorted ascending against the
// image's rank, one curve per run, drawn by gnuplot.
void write_observer_graph(const std::vector<RunOutcome>& runs, const std::string& measure,
                          const std::filesystem::path& dir) {
  std::string plot;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& values = measure == "cd"   ? runs[k].local_cd
                         : measure == "fa" ? runs[k].local_fa
                                           : runs[k].local_mcc;
    if (values.empty()) continue;  // e.g. local cd of a run without images with smoke
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const std::string data =
        "observer_" + measure + "_" + runs[k].method + "-" + runs[k].variant + ".dat";
    std::ofstream out(dir / data);
    for (std::size_t i = 0; i < sorted.size(); ++i)
      out << i << " " << sorted[i] << "\n";
    plot += std::string(plot.empty() ? "plot " : ", ") + "'" + (dir / data).string() +
            "' with lines lw 2 title '" + runs[k].method + " " + runs[k].variant + "'";
  }
  // Gnuplot refuses a plot without points: an empty frame that says why.
  if (plot.empty())
    plot =
        "set label 1 'no images for this measure' at graph 0.5,0.5 center\n"
        "set xrange [0:1]\nplot 2 notitle";
  const auto script = dir / ("observer_" + measure + ".gp");
  std::ofstream gp(script);
  gp << "set terminal png size 900,600\nset output '"
     << (dir / ("observer_" + measure + ".png")).string() << "'\n"
     << "set title 'Observer quality graph: local " << measure
     << "'\nset xlabel 'image rank'\nset ylabel 'local " << measure << "'\nset yrange ["
     << (measure == "mcc" ? "-1" : "0") << ":1]\nset key left top\nset grid\n"
     << plot << "\n";
  gp.close();
  const std::string command = "gnuplot '" + script.string() + "' 2>&1";
  if (std::system(command.c_str()) != 0)
    throw DatasetError("gnuplot failed on " + script.string() + " (is gnuplot installed?)");
}

}  // namespace

void write_report(const std::vector<RunOutcome>& runs, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  json summary = {{"schema", 1}, {"runs", json::array()}};
  for (const auto& r : runs)
    summary["runs"].push_back(run_json(r));
  std::ofstream(dir / "summary.json") << summary.dump(1) << "\n";
  write_tables(summary, dir / "tables.md");
  for (const char* measure : {"cd", "fa", "mcc"})
    write_observer_graph(runs, measure, dir);
}

}  // namespace vigil::eval
