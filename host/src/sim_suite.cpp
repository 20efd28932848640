// vigil sim suite: a standard evaluation suite shaped like the paper's database (§6): terrain,
// maps, and sequences with smoke from 1 km to beyond 10 km and false-alarm phenomena.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "sequence_writer.hpp"
#include "site_setup.hpp"
#include "vigil/host/commands.hpp"
#include "vigil/maps/noise.hpp"
#include "vigil/storage/map_store.hpp"
#include "vigil/storage/preset_layers.hpp"

namespace vigil::host {
namespace {

namespace fs = std::filesystem;
using sim::Distractor;

// Distance bands of the plume sources (m): near to beyond 10 km, as in Table 1 of the paper.
constexpr double kBands[][2] = {{1000, 2000}, {2000, 3500},  {3500, 5000},
                                {5000, 7000}, {7000, 10000}, {10000, 14000}};
const Distractor kAll[] = {
    Distractor::clouds,        Distractor::cloud_shadows,     Distractor::vegetation_sway,
    Distractor::water_glitter, Distractor::illumination_ramp, Distractor::auto_exposure,
    Distractor::mast_shake};

struct Planned {
  std::string id, preset;
  sim::SceneSpec scene;
};

// A site of the suite with its maps: the generated terrain, or the real DEM.
struct SuiteSite {
  LoadedSite site;
  std::string maps_name;  // the store's file name in the suite directory
  std::vector<maps::PresetMaps> preset_maps;
  std::vector<maps::Camera> cameras;
};

// A ground pixel of the preset within the distance band, well inside the image (the plume rises
// from it); nullopt when the view has none.
std::optional<std::size_t> pick_source(const maps::PresetMaps& m, double lo, double hi,
                                       std::uint64_t seed) {
  for (std::uint64_t attempt = 0; attempt < 200000; ++attempt) {
    const int u = int(maps::uniform(seed, 2 * attempt) * m.width_px);
    const int v = int(maps::uniform(seed, 2 * attempt + 1) * m.height_px);
    if (u < m.width_px / 10 || u > m.width_px * 9 / 10 || v < m.height_px / 5) continue;
    const std::size_t i = m.index(u, v);
    if (m.pixel_class[i] == maps::PixelClass::terrain && m.distance_m[i] >= lo &&
        m.distance_m[i] < hi)
      return i;
  }
  return std::nullopt;
}

// Builds the site's maps and FRI into DIR/maps_name and loads them back for rendering.
SuiteSite prepare_site(const fs::path& dir, const std::string& site_file, const std::string& dem,
                       const std::string& layers, const std::string& weather,
                       const std::string& maps_name) {
  const std::string db = (dir / maps_name).string();
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm"})
    fs::remove(db + suffix, ignored);
  std::ostringstream quiet;
  MapsBuildArgs build;
  build.site_path = site_file;
  build.dem_paths = {dem};
  build.db_path = db;
  build.progress = false;
  maps_build(build, quiet);
  // The fire risk index layer, so the adaptive variants' FRI verification has its map (§5).
  RiskBuildArgs risk;
  risk.db_path = db;
  risk.layers_path = layers;
  risk.weather_path = weather;
  risk_build(risk, quiet);

  SuiteSite out{load_site(parse_site_file(site_file), {dem}, std::nullopt), maps_name, {}, {}};
  const auto& camera_config = out.site.config.cameras.front();
  auto store = storage::MapStore::open_read_only(db);
  for (const auto& p : camera_config.presets) {
    out.preset_maps.push_back(storage::preset_maps_from_layers(
        store.read_layers(camera_config.id, p.id, storage::kGeometryKind)));
    out.cameras.emplace_back(camera_config.intrinsics_for(p), p.orientation,
                             maps::Vec3(0, 0, out.site.camera_z_m));
  }
  return out;
}

// `count` sequences of the site's first camera, the first `smoke` of them with a plume, named
// prefix + smoke|clear + number; seeds drawn from `seed` and the sequence number.
std::vector<Planned> plan_sequences(const SuiteSite& where, const std::string& prefix, int first,
                                    int count, int smoke_count, std::uint64_t seed_base) {
  const auto& camera_config = where.site.config.cameras.front();
  std::vector<Planned> plan;
  for (int s = first; s < first + count; ++s) {
    const std::uint64_t seed = maps::mix(seed_base * 1000003 + std::uint64_t(s));
    std::size_t preset = std::size_t(s) % camera_config.presets.size();
    const bool smoke = s - first < smoke_count;
    Planned p;
    char id[48];
    std::snprintf(id, sizeof id, "%s%s%02d", prefix.c_str(), smoke ? "smoke" : "clear", s);
    p.id = id;
    p.preset = camera_config.presets[preset].id;
    auto& scene = p.scene;
    scene.seed = seed;
    scene.visibility_m = 15000 + 25000 * maps::uniform(seed, 1);
    scene.sun_azimuth_deg = 120 + 140 * maps::uniform(seed, 2);
    scene.sun_elevation_deg = 15 + 35 * maps::uniform(seed, 3);
    const int distractors =
        smoke ? int(3 * maps::uniform(seed, 4)) : 3 + int(2 * maps::uniform(seed, 4));
    for (int k = 0; k < distractors; ++k) {
      const Distractor d = kAll[std::size_t(7 * maps::uniform(seed, 10 + std::uint64_t(k)))];
      if (std::find(scene.distractors.begin(), scene.distractors.end(), d) ==
          scene.distractors.end())
        scene.distractors.push_back(d);
    }
    if (smoke) {
      const auto& band = kBands[std::size_t(s) % std::size(kBands)];
      // Where the sequence's preset has no ground in the band, the next preset that has is taken;
      // only where none has (small terrains, a ridge in front of the mast) is the band widened
      // rather than the sequence lost: the suite keeps its shape.
      std::optional<std::size_t> pixel;
      const std::size_t presets = camera_config.presets.size();
      for (double widen = 1.0; !pixel && widen < 64.0; widen *= 2.0)
        for (std::size_t k = 0; k < presets && !pixel; ++k) {
          const std::size_t candidate = (std::size_t(s) + k) % presets;
          pixel = pick_source(where.preset_maps[candidate], band[0] / widen, band[1] * widen, seed);
          if (pixel) preset = candidate;
        }
      if (!pixel) throw ConfigError("camera " + camera_config.id + " sees no terrain for a plume");
      p.preset = camera_config.presets[preset].id;
      const auto en = where.site.terrain.frame.forward(where.preset_maps[preset].lat_deg[*pixel],
                                                       where.preset_maps[preset].lon_deg[*pixel]);
      sim::PlumeSpec plume;
      plume.east_m = en.x();
      plume.north_m = en.y();
      plume.start_s = 10 + 30 * maps::uniform(seed, 5);
      // Our choice, after ALGORITHMS.md E.1: 8-30 m^2/s with heavy-tailed bursts around it.
      plume.growth_m2_s = 8 + 22 * maps::uniform(seed, 6);
      plume.burst_sigma_m2_s = 15;
      plume.rise_m_s = 0.5 + 1.0 * maps::uniform(seed, 7);
      const double wind = 4 * maps::uniform(seed, 8), heading = 2 * M_PI * maps::uniform(seed, 9);
      plume.wind_east_m_s = wind * std::sin(heading);
      plume.wind_north_m_s = wind * std::cos(heading);
      plume.opacity = 0.35 + 0.3 * maps::uniform(seed, 11);
      scene.plumes.push_back(plume);
    }
    plan.push_back(std::move(p));
  }
  return plan;
}

struct Job {
  const SuiteSite* where;
  Planned planned;
};

}  // namespace

int sim_suite(const SimSuiteArgs& args, std::ostream& out) {
  const fs::path dir = args.out_dir;
  const std::string dem = (dir / "terrain" / "terrain.tif").string();
  std::ostringstream quiet;
  terrain_generate({dem, args.seed, args.terrain_size_posts, 30.0}, quiet);
  const std::string weather = (dir / "terrain" / "terrain.weather.csv").string();
  std::vector<SuiteSite> sites;
  sites.push_back(prepare_site(dir, (dir / "terrain" / "terrain.site.toml").string(), dem,
                               (dir / "terrain" / "terrain.layers.toml").string(), weather,
                               "maps.db"));
  if (args.real_site) {
    // The real DEM's fire risk from its terrain alone (slope, aspect, elevation; no fuel or
    // roads known), under the synthetic sample weather: docs/SIMULATOR.md.
    const fs::path layers = dir / "real" / "real.layers.toml";
    fs::create_directories(layers.parent_path());
    std::ofstream(layers) << "# Fire risk of the real site from its DEM only (no GIS layers).\n"
                          << "[terrain]\ndem = \"" << fs::absolute(*args.real_dem).string()
                          << "\"\n";
    sites.push_back(prepare_site(dir, *args.real_site, *args.real_dem, layers.string(), weather,
                                 "real-maps.db"));
  }
  std::vector<Job> jobs;
  for (auto& p : plan_sequences(sites[0], "", 0, args.sequences, args.smoke_sequences, args.seed))
    jobs.push_back({&sites[0], std::move(p)});
  if (sites.size() > 1)
    for (auto& p : plan_sequences(sites[1], "real-", args.sequences, args.real_sequences,
                                  args.real_smoke_sequences, args.seed))
      jobs.push_back({&sites[1], std::move(p)});

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<int> smoke_frames(jobs.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const SuiteSite& where = *jobs[k].where;
    const Planned& planned = jobs[k].planned;
    const auto& camera_config = where.site.config.cameras.front();
    const std::size_t preset =
        std::size_t(std::find_if(camera_config.presets.begin(), camera_config.presets.end(),
                                 [&](const auto& p) { return p.id == planned.preset; }) -
                    camera_config.presets.begin());
    const sim::SceneRenderer renderer(where.cameras[preset], where.preset_maps[preset],
                                      where.site.terrain, planned.scene);
    smoke_frames[k] = write_sequence(
        renderer,
        {planned.id,
         args.frames,
         1.0,
         80,
         {where.site.config.id, camera_config.id, planned.preset, "../" + where.maps_name}},
        dir / planned.id);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int total_smoke = 0, with_smoke = 0;
  for (int f : smoke_frames) {
    total_smoke += f;
    with_smoke += f > 0;
  }
  const int frames = int(jobs.size()) * args.frames;
  out << "suite " << dir.string() << " (seed " << args.seed << "): " << jobs.size()
      << " sequences (" << with_smoke << " with smoke";
  if (sites.size() > 1)
    out << "; " << args.real_sequences << " on " << sites[1].site.config.id << ", "
        << fs::path(*args.real_dem).filename().string();
  out << "), " << frames << " frames (" << total_smoke << " with smoke), rendered in " << std::fixed
      << std::setprecision(1) << seconds << " s (" << frames / std::max(seconds, 1e-9)
      << " frames/s); maps " << (dir / "maps.db").string() << "\n";
  return 0;
}

}  // namespace vigil::host
