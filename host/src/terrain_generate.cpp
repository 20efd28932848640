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
  const auto [lo, hi] = std::minmax_element(terrain.heights_m.begin(), terrain.heights_m.end());
  out << "synthetic terrain (seed " << args.seed << "): " << spec.cols << " x " << spec.rows
      << " posts at " << spec.spacing_m << " m, heights " << std::fixed << std::setprecision(0)
      << *lo << ".." << *hi << " m\n"
      << "  heights: " << files.dem_path << "\n  water:   " << files.water_path
      << "\n  site:    " << site.string() << "\n";
  return 0;
}

}  // namespace vigil::host
