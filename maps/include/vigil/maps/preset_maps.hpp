#pragma once
// Per-pixel map products of one camera preset (paper §3-4.1): what every pixel sees, where,
// how far, and how many square metres of the world it covers.

#include <cstdint>
#include <functional>
#include <vector>

#include "vigil/maps/camera.hpp"
#include "vigil/maps/site_terrain.hpp"

namespace vigil::maps {

enum class PixelClass : std::uint8_t { terrain = 0, sky = 1, beyond = 2, water = 3 };
const char* to_string(PixelClass c);

enum class Traversal { hierarchical, dense };

struct CastOptions {
  double max_range_m = 40000.0;
  Traversal traversal = Traversal::hierarchical;
  // Half-length of the Fig. 4 probe segment. Projection is linear at this scale, so the value
  // only needs to be large against rounding and small against the terrain's curvature.
  double coverage_probe_m = 1.0;
  // Called from one thread with (rows done, rows in all).
  std::function<void(int, int)> progress;
};

struct PresetMaps {
  int width_px = 0;
  int height_px = 0;
  std::vector<PixelClass> pixel_class;
  std::vector<double> lat_deg, lon_deg;  // NaN where the pixel has no ground point
  std::vector<float> elevation_m, distance_m, coverage_m2;

  std::size_t index(int u, int v) const { return std::size_t(v) * width_px + u; }
};

// The camera's position and orientation are in the terrain's local frame.
PresetMaps build_preset_maps(const Camera& camera, const SiteTerrain& terrain,
                             const CastOptions& options);

// Pixel coverage by the paper's Fig. 4 method: two points +-d at the ground point's height on
// a line parallel to the image plane are projected, giving metres per pixel horizontally;
// likewise along the image plane's vertical; coverage = product (= d^2 for square pixels).
double pixel_coverage_m2(const Camera& camera, const Vec3& point_enu_m, double probe_m);

struct MapSummary {
  std::size_t pixels = 0, terrain = 0, water = 0, sky = 0, beyond = 0;
  double distance_min_m = 0, distance_median_m = 0, distance_max_m = 0;
  double coverage_min_m2 = 0, coverage_max_m2 = 0;
};
MapSummary summarize(const PresetMaps& maps);

}  // namespace vigil::maps
