#pragma once
// Synthetic mast scenes with ground truth (ALGORITHMS.md E): what a preset's camera sees of the
// terrain, shaded from the DEM and the sun, through haze, with smoke plumes at geographic
// positions (occluded by terrain) and the phenomena that cause false alarms. Pure: maps and
// specs in, images out; same seed, same bytes.

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>
#include <vector>

#include "vigil/maps/preset_maps.hpp"
#include "vigil/maps/site_terrain.hpp"

namespace vigil::sim {

struct PlumeSpec {
  double east_m = 0, north_m = 0;  // source in the site's local frame
  double start_s = 0;
  double growth_m2_s = 16.04;     // frontal area rate of spread (paper §5: mean 16.04 m^2/s)
  double burst_sigma_m2_s = 0.0;  // per-second random variation of the rate (heavy tail), >= 0
  double rise_m_s = 1.5;
  double wind_east_m_s = 1.0, wind_north_m_s = 0.0;
  double opacity = 0.55;  // core opacity of a young plume
};

enum class Distractor {
  clouds,
  cloud_shadows,
  vegetation_sway,
  water_glitter,
  illumination_ramp,
  auto_exposure,
  mast_shake
};

struct SceneSpec {
  std::uint64_t seed = 1;
  double sun_azimuth_deg = 200, sun_elevation_deg = 35;
  double visibility_m = 30000;  // Koschmieder: beta = 3.912 / V
  double noise_sigma_dn = 1.5;
  std::vector<PlumeSpec> plumes;
  std::vector<Distractor> distractors;
  double cloud_speed_m_s = 8.0;             // drift of clouds and their shadows
  double illumination_ramp_per_s = -0.002;  // relative gain change per second (sunset)
};

struct SimFrame {
  cv::Mat3b image;                         // before JPEG
  cv::Mat1b smoke_mask;                    // membership 0..255
  bool smoke = false;                      // any pixel with membership >= 0.5
  std::optional<double> smoke_distance_m;  // distance of the nearest visible plume's source
  // The smoke's peak apparent luminance contrast over its member pixels (membership >= 0.5):
  // |Y with smoke - Y without| / Y without, through the haze, before gain and noise. 0 without
  // smoke.
  double smoke_contrast = 0.0;
  // The mast shake applied to the frame, px: its content (and the mask) moved by it; zero
  // without the mast-shake distractor.
  cv::Point2d shake_px;
};

class SceneRenderer {
 public:
  // The camera and the maps of its preset; the terrain supplies normals for shading.
  SceneRenderer(const maps::Camera& camera, const maps::PresetMaps& maps,
                const maps::SiteTerrain& terrain, SceneSpec spec);
  SimFrame render(double t_s) const;

  // Where a plume's source appears in the image (nullopt behind the camera).
  std::optional<cv::Point2d> project_source(const PlumeSpec& plume) const;
  // The plume's total frontal area (m^2) at time t, as calibrated.
  static double frontal_area_m2(const PlumeSpec& plume, double t_s, std::uint64_t seed);

 private:
  maps::Camera camera_;
  const maps::PresetMaps& maps_;
  const maps::SiteTerrain& terrain_;
  SceneSpec spec_;
  cv::Mat3f background_;  // shaded, tinted, hazed terrain and sky, in [0, 255]
  cv::Mat1f haze_;        // 1 - transmission per pixel
};

}  // namespace vigil::sim
