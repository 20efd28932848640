#include "vigil/maps/preset_maps.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace vigil::maps {

const char* to_string(PixelClass c) {
  switch (c) {
    case PixelClass::terrain:
      return "terrain";
    case PixelClass::sky:
      return "sky";
    case PixelClass::beyond:
      return "beyond";
    case PixelClass::water:
      return "water";
  }
  return "?";
}

double pixel_coverage_m2(const Camera& camera, const Vec3& p, double probe_m) {
  const Vec3 forward = camera.forward();
  Vec3 across = forward.cross(Vec3::UnitZ());  // horizontal and parallel to the image plane
  if (across.norm() < 1e-9) across = camera.world_to_camera().row(0).transpose();
  across.normalize();
  const Vec3 along = across.cross(forward).normalized();  // the image plane's vertical
  auto metres_per_pixel = [&](const Vec3& axis) {
    const auto a = camera.project(p + probe_m * axis), b = camera.project(p - probe_m * axis);
    if (!a || !b) return std::numeric_limits<double>::quiet_NaN();
    return 2.0 * probe_m / (*a - *b).norm();
  };
  return metres_per_pixel(across) * metres_per_pixel(along);
}

PresetMaps build_preset_maps(const Camera& camera, const SiteTerrain& terrain,
                             const CastOptions& options) {
  const int w = camera.intrinsics().width_px, h = camera.intrinsics().height_px;
  PresetMaps m;
  m.width_px = w;
  m.height_px = h;
  const std::size_t n = std::size_t(w) * h;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  m.pixel_class.assign(n, PixelClass::beyond);
  m.lat_deg.assign(n, nan);
  m.lon_deg.assign(n, nan);
  m.elevation_m.assign(n, float(nan));
  m.distance_m.assign(n, float(nan));
  m.coverage_m2.assign(n, float(nan));

  const TerrainModel& model = terrain.model;
  const EarthModel& earth = model.earth();
  const Vec3 origin = camera.position_enu_m();
  std::atomic<int> rows_done{0};

#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Vec3 dir = camera.ray_direction(u, v);
      const RayHit hit = options.traversal == Traversal::hierarchical
                             ? model.cast(origin, dir, options.max_range_m)
                             : model.cast_dense(origin, dir, options.max_range_m);
      const std::size_t i = m.index(u, v);
      if (hit.outcome != RayOutcome::terrain) {
        m.pixel_class[i] = hit.outcome == RayOutcome::sky ? PixelClass::sky : PixelClass::beyond;
        continue;
      }
      const Vec3 p =
          origin + hit.t_m * dir;  // apparent position (curvature and refraction applied)
      const double horizontal = std::hypot(p.x(), p.y());
      const double elevation = model.raw().bilinear(p.x(), p.y());
      const auto geo = terrain.geodetic.at(p.x(), p.y());
      // Slant distance between the true positions (refraction only bends the line of sight): on a
      // sphere, chord^2 = (h2 - h1)^2 + 2 (R + h1)(R + h2)(1 - cos(s / R)), to s^4 / R^2 terms.
      const double r = earth.radius_m;
      const double height_gap = elevation - origin.z();
      const double arc_term = earth.curvature ? (1 + origin.z() / r) * (1 + elevation / r) : 1.0;
      m.pixel_class[i] = terrain.is_water(p.x(), p.y()) ? PixelClass::water : PixelClass::terrain;
      m.lat_deg[i] = geo.x();
      m.lon_deg[i] = geo.y();
      m.elevation_m[i] = float(elevation);
      m.distance_m[i] =
          float(std::sqrt(height_gap * height_gap + horizontal * horizontal * arc_term));
      m.coverage_m2[i] = float(pixel_coverage_m2(camera, p, options.coverage_probe_m));
    }
    const int done = ++rows_done;
    if (options.progress && (done % 16 == 0 || done == h)) {
#pragma omp critical(vigil_progress)
      options.progress(done, h);
    }
  }
  return m;
}

MapSummary summarize(const PresetMaps& m) {
  MapSummary s;
  s.pixels = m.pixel_class.size();
  std::vector<float> distances;
  distances.reserve(s.pixels);
  s.coverage_min_m2 = std::numeric_limits<double>::infinity();
  s.coverage_max_m2 = 0.0;
  for (std::size_t i = 0; i < s.pixels; ++i) {
    switch (m.pixel_class[i]) {
      case PixelClass::terrain:
        ++s.terrain;
        break;
      case PixelClass::water:
        ++s.water;
        break;
      case PixelClass::sky:
        ++s.sky;
        continue;
      case PixelClass::beyond:
        ++s.beyond;
        continue;
    }
    distances.push_back(m.distance_m[i]);
    s.coverage_min_m2 = std::min(s.coverage_min_m2, double(m.coverage_m2[i]));
    s.coverage_max_m2 = std::max(s.coverage_max_m2, double(m.coverage_m2[i]));
  }
  if (distances.empty()) {
    s.coverage_min_m2 = 0.0;
    return s;
  }
  const auto mid = distances.begin() + distances.size() / 2;
  std::nth_element(distances.begin(), mid, distances.end());
  s.distance_median_m = *mid;
  const auto [lo, hi] = std::minmax_element(distances.begin(), distances.end());
  s.distance_min_m = *lo;
  s.distance_max_m = *hi;
  return s;
}

}  // namespace vigil::maps
