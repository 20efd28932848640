// Reports of an evaluation: summary.json, the paper's Tables 1 and 2, observer quality graphs.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>

#include "vigil/eval/runner.hpp"

namespace vigil::eval {
namespace {

using nlohmann::json;

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

json optional_json(const auto& v) {
  return v ? json(*v) : json(nullptr);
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
                            {"misplaced_alarm_frames", s.misplaced_alarms}});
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
          {"per_sequence", per_sequence}};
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
