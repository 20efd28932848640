#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "vigil/host/commands.hpp"
#include "vigil/maps/dem_loader.hpp"
#include "vigil/maps/synthetic_dataset.hpp"

namespace vigil::host {
namespace {

// A site file matching the synthetic terrain: the paper's camera on the mast hill, three presets
// (the far ridges to the north, the lake to the north-west, the hills to the north-east).
void write_demo_site(const std::string& path, const maps::SyntheticDatasetFiles& files) {
  std::ofstream f(path);
  if (!f) throw maps::InputError(path + ": cannot write the site file");
  f << std::setprecision(10);
  f << "# Site on the synthetic terrain written by `vigil terrain generate` (synthetic data).\n"
    << "[site]\nid = \"demo\"\nlat_deg = " << files.mast_lat_deg
    << "\nlon_deg = " << files.mast_lon_deg << "\nmast_height_m = 15.0\n\n"
    << "[terrain]\nrefraction_k = 0.13\nmax_range_m = 40000\nwater_raster = \""
    << std::filesystem::path(files.water_path).filename().string() << "\"\n\n"
    << "[[cameras]]\nid = \"cam0\"\nwidth_px = 1200\nheight_px = 676\n"
    << "fx_px = 1423.0\nfy_px = 1423.0\ncx_px = 600.0\ncy_px = 338.0\n\n"
    << "[[cameras.presets]]\nid = \"p01\"\npan_deg = 0.0\ntilt_deg = -1.0\n\n"
    << "[[cameras.presets]]\nid = \"p02\"\npan_deg = 330.0\ntilt_deg = -2.5\n\n"
    << "[[cameras.presets]]\nid = \"p03\"\npan_deg = 45.0\ntilt_deg = -0.5\n";
}

std::string file_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// The fire-risk layers file for the synthetic GIS sample (docs/FIRE_RISK.md).
void write_demo_layers(const std::string& path, const maps::SyntheticDatasetFiles& files) {
  std::ofstream f(path);
  if (!f) throw maps::InputError(path + ": cannot write the layers file");
  f << "# Fire-risk layers of the synthetic terrain (synthetic sample data, not real GIS).\n"
    << "[fuel]\nraster = \"" << file_name(files.fuel_path) << "\"\nweight = 0.35\ndefault = 0.5\n\n"
    << "[fuel.hazard]\n1 = 1.0   # pine forest\n2 = 0.9   # maquis\n3 = 0.7   # grassland\n"
    << "4 = 0.3   # farmland\n5 = 0.0   # bare rock\n6 = 0.1   # urban\n7 = 0.0   # water\n\n"
    << "[terrain]\ndem = \"" << file_name(files.dem_path)
    << "\"\nslope_weight = 0.15\naspect_weight = 0.10\n"
    << "elevation_weight = 0.05\n\n"
    << "[roads]\nvector = \"" << file_name(files.roads_path)
    << "\"\nweight = 0.15\ndistance_m = 2000\n\n"
    << "[settlements]\nvector = \"" << file_name(files.settlements_path)
    << "\"\nweight = 0.10\ndistance_m = 3000\n\n"
    << "[history]\npoints = \"" << file_name(files.fires_path)
    << "\"\nweight = 0.10\nbandwidth_m = 1500\n\n"
    << "[weather]\nalpha = 0.3\nfwi_full = 50\n\n[grid]\nresolution_m = 60\n";
}

// Thirty days of a Mediterranean July at noon, drying out towards a hot, breezy end, with two
// showers; the same for every seed so that the demo's numbers stay comparable.
void write_demo_weather(const std::string& path, double lat_deg, double lon_deg) {
  std::ofstream f(path);
  if (!f) throw maps::InputError(path + ": cannot write the weather file");
  f << "long,lat,yr,mon,day,temp,rh,ws,prec\n";
  for (int day = 1; day <= 30; ++day) {
    const double t = 25.0 + 4.0 * day / 30.0 + 2.0 * std::sin(day * 1.3);
    const double rh = std::clamp(55.0 - 25.0 * day / 30.0 + 8.0 * std::cos(day * 0.9), 12.0, 95.0);
    const double ws = 6.0 + 8.0 * day / 30.0 + 4.0 * std::sin(day * 2.1);
    const double rain = (day == 6) ? 12.0 : (day == 17) ? 3.5 : 0.0;
    f << std::setprecision(6) << lon_deg << "," << lat_deg << ",2026,7," << day << ","
      << std::setprecision(3) << t << "," << rh << "," << ws << "," << rain << "\n";
  }
}

}  // namespace

int terrain_generate(const TerrainGenerateArgs& args, std::ostream& out) {
  maps::SyntheticTerrainSpec spec{args.seed, args.size_posts, args.size_posts, args.spacing_m};
  const auto terrain = maps::generate_synthetic_terrain(spec);
  if (const auto dir = std::filesystem::path(args.out_path).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir);
  const auto files = maps::write_synthetic_terrain(terrain, args.out_path);
  std::filesystem::path site(args.out_path);
  site.replace_extension(".site.toml");
  write_demo_site(site.string(), files);
  std::filesystem::path layers(args.out_path), weather(args.out_path);
  layers.replace_extension(".layers.toml");
  weather.replace_extension(".weather.csv");
  write_demo_layers(layers.string(), files);
  write_demo_weather(weather.string(), files.mast_lat_deg, files.mast_lon_deg);
  const auto [lo, hi] = std::minmax_element(terrain.heights_m.begin(), terrain.heights_m.end());
  out << "synthetic terrain (seed " << args.seed << "): " << spec.cols << " x " << spec.rows
      << " posts at " << spec.spacing_m << " m, heights " << std::fixed << std::setprecision(0)
      << *lo << ".." << *hi << " m\n"
      << "  heights: " << files.dem_path << "\n  water:   " << files.water_path
      << "\n  site:    " << site.string() << "\n";
  return 0;
}

}  // namespace vigil::host
