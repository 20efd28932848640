// vigil sim: render a scenario (TOML, docs/SIMULATOR.md) as a dataset with ground truth.
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "sequence_writer.hpp"
#include "site_setup.hpp"
#include "toml_reader.hpp"
#include "vigil/eval/dataset.hpp"
#include "vigil/host/commands.hpp"
#include "vigil/sim/scene.hpp"

namespace vigil::host {
namespace {

namespace fs = std::filesystem;

struct Scenario {
  std::string id, camera, preset;
  int frames = 60;
  double fps = 1.0;
  int jpeg_quality = 80;
  sim::SceneSpec scene;
  // Plume sources as given: geodetic, or bearing + distance from the mast.
  struct Source {
    std::optional<double> lat, lon, bearing_deg, distance_m;
  };
  std::vector<Source> sources;
};

const std::map<std::string, sim::Distractor> kDistractors = {
    {"clouds", sim::Distractor::clouds},
    {"cloud_shadows", sim::Distractor::cloud_shadows},
    {"vegetation_sway", sim::Distractor::vegetation_sway},
    {"water_glitter", sim::Distractor::water_glitter},
    {"illumination_ramp", sim::Distractor::illumination_ramp},
    {"auto_exposure", sim::Distractor::auto_exposure},
    {"mast_shake", sim::Distractor::mast_shake}};

Scenario parse_scenario(const std::string& path) {
  const toml::table root = parse_toml(read_config_text(path, "scenario file"), path);
  Scenario s;
  const toml::node* seq = root.get("sequence");
  if (!seq || !seq->as_table())
    TableReader(root, path, "").fail_at(root.source(), "the file has no [sequence] table");
  {
    TableReader r(*seq->as_table(), path, "sequence");
    s.id = r.text("id");
    s.camera = r.text("camera");
    s.preset = r.text("preset");
    s.frames = r.positive_int("frames", 100000);
    s.fps = r.optional_number("fps", 0.01, 100).value_or(1.0);
    s.jpeg_quality = int(r.optional_number("jpeg_quality", 10, 100).value_or(80));
    s.scene.seed = std::uint64_t(r.optional_number("seed", 0, 1e15).value_or(1));
    s.scene.visibility_m =
        r.optional_number("visibility_m", 100, 1e6).value_or(s.scene.visibility_m);
    s.scene.sun_azimuth_deg =
        r.optional_number("sun_azimuth_deg", 0, 360).value_or(s.scene.sun_azimuth_deg);
    s.scene.sun_elevation_deg =
        r.optional_number("sun_elevation_deg", -10, 90).value_or(s.scene.sun_elevation_deg);
    s.scene.noise_sigma_dn =
        r.optional_number("noise_sigma_dn", 0, 50).value_or(s.scene.noise_sigma_dn);
    if (const toml::node* d = r.find("distractors")) {
      const auto* list = d->as_array();
      if (!list) r.fail_at(d->source(), "sequence.distractors must be a list of names");
      for (const auto& item : *list) {
        const auto* name = item.as_string();
        const auto it = name ? kDistractors.find(name->get()) : kDistractors.end();
        if (it == kDistractors.end())
          r.fail_at(item.source(),
                    "unknown distractor (clouds, cloud_shadows, vegetation_sway, water_glitter, "
                    "illumination_ramp, auto_exposure, mast_shake)");
        s.scene.distractors.push_back(it->second);
      }
    }
    r.reject_unknown_keys();
  }
  if (const toml::node* plumes = root.get("plumes")) {
    const auto* list = plumes->as_array();
    if (!list || !list->is_array_of_tables())
      TableReader(root, path, "").fail_at(plumes->source(), "plumes must be [[plumes]] tables");
    for (std::size_t k = 0; k < list->size(); ++k) {
      TableReader r(*list->get(k)->as_table(), path, "plumes[" + std::to_string(k) + "]");
      Scenario::Source src{
          r.optional_number("lat_deg", -90, 90), r.optional_number("lon_deg", -180, 180),
          r.optional_number("bearing_deg", -360, 360), r.optional_number("distance_m", 10, 200000)};
      if (!((src.lat && src.lon) || (src.bearing_deg && src.distance_m)))
        r.fail_at(list->get(k)->source(),
                  "a plume needs lat_deg + lon_deg or bearing_deg + distance_m");
      sim::PlumeSpec p;
      p.start_s = r.optional_number("start_s", 0, 1e6).value_or(0);
      p.growth_m2_s = r.optional_number("growth_m2_s", 0, 1e4).value_or(p.growth_m2_s);
      p.burst_sigma_m2_s = r.optional_number("burst_sigma_m2_s", 0, 1e4).value_or(0);
      p.rise_m_s = r.optional_number("rise_m_s", 0, 50).value_or(p.rise_m_s);
      p.wind_east_m_s = r.optional_number("wind_east_m_s", -50, 50).value_or(p.wind_east_m_s);
      p.wind_north_m_s = r.optional_number("wind_north_m_s", -50, 50).value_or(p.wind_north_m_s);
      p.opacity = r.optional_number("opacity", 0.01, 1).value_or(p.opacity);
      r.reject_unknown_keys();
      s.scene.plumes.push_back(p);
      s.sources.push_back(src);
    }
  }
  return s;
}

}  // namespace

int write_sequence(const sim::SceneRenderer& renderer, const SequenceToWrite& seq,
                   const std::filesystem::path& dir) {
  eval::Dataset d;
  d.dir = dir;
  d.sequence_id = seq.id;
  d.fps = seq.fps;
  d.source = seq.source;
  fs::create_directories(d.dir / "frames");
  fs::create_directories(d.dir / "masks");
  const std::vector<int> jpeg = {cv::IMWRITE_JPEG_QUALITY, seq.jpeg_quality};
  int smoke_frames = 0;
  for (int k = 0; k < seq.frames; ++k) {
    const double t = k / seq.fps;
    const sim::SimFrame f = renderer.render(t);
    char name[32];
    std::snprintf(name, sizeof name, "%06d", k);
    eval::FrameEntry e;
    e.image = std::string("frames/") + name + ".jpg";
    e.t_s = t;
    e.smoke = f.smoke;
    e.mask = std::string("masks/") + name + ".png";
    e.smoke_distance_m = f.smoke_distance_m;
    if (f.smoke) e.smoke_contrast = f.smoke_contrast;
    e.shake_px = f.shake_px;
    // Level-1 deflate with the default strategy: OpenCV's default (RLE) decodes ~4x slower, and
    // the evaluation reads every mask.
    if (!cv::imwrite((d.dir / e.image).string(), f.image, jpeg) ||
        !cv::imwrite((d.dir / *e.mask).string(), f.smoke_mask, {cv::IMWRITE_PNG_COMPRESSION, 1}))
      throw ConfigError((d.dir / e.image).string() + ": cannot write");
    smoke_frames += f.smoke;
    d.frames.push_back(e);
  }
  eval::write_manifest(d);
  return smoke_frames;
}

int simulate(const SimArgs& args, std::ostream& out) {
  Scenario scenario = parse_scenario(args.scenario_path);
  LoadedSite site = load_site(parse_site_file(args.site_path), args.dem_paths, std::nullopt);
  const CameraConfig* camera_config = nullptr;
  const PresetConfig* preset_config = nullptr;
  for (const auto& c : site.config.cameras)
    for (const auto& p : c.presets)
      if (c.id == scenario.camera && p.id == scenario.preset) {
        camera_config = &c;
        preset_config = &p;
      }
  if (!preset_config)
    throw ConfigError(args.scenario_path + ": camera '" + scenario.camera + "' preset '" +
                      scenario.preset + "' is not in " + args.site_path);
  for (std::size_t k = 0; k < scenario.sources.size(); ++k) {
    const auto& src = scenario.sources[k];
    Eigen::Vector2d en;
    if (src.lat)
      en = site.terrain.frame.forward(*src.lat, *src.lon);
    else
      en = Eigen::Vector2d(std::sin(*src.bearing_deg * M_PI / 180),
                           std::cos(*src.bearing_deg * M_PI / 180)) *
           *src.distance_m;
    scenario.scene.plumes[k].east_m = en.x();
    scenario.scene.plumes[k].north_m = en.y();
  }
  const maps::Camera camera(camera_config->intrinsics_for(*preset_config),
                            preset_config->orientation, maps::Vec3(0, 0, site.camera_z_m));
  maps::CastOptions cast;
  cast.max_range_m = site.config.max_range_m;
  const maps::PresetMaps maps = maps::build_preset_maps(camera, site.terrain, cast);
  const sim::SceneRenderer renderer(camera, maps, site.terrain, scenario.scene);

  eval::SequenceSource source{site.config.id, scenario.camera, scenario.preset, std::nullopt};
  if (args.maps_db)
    source.maps_db = fs::relative(fs::absolute(*args.maps_db), fs::absolute(args.out_dir)).string();
  const auto t0 = std::chrono::steady_clock::now();
  const int smoke_frames = write_sequence(
      renderer, {scenario.id, scenario.frames, scenario.fps, scenario.jpeg_quality, source},
      args.out_dir);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << "sequence " << scenario.id << ": " << scenario.frames << " frames (" << smoke_frames
      << " with smoke) in " << std::fixed << std::setprecision(2) << seconds << " s ("
      << std::setprecision(1) << scenario.frames / std::max(seconds, 1e-9) << " frames/s) -> "
      << (fs::path(args.out_dir) / "manifest.json").string() << "\n";
  return 0;
}

}  // namespace vigil::host
