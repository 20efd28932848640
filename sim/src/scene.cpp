#include "vigil/sim/scene.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "vigil/maps/noise.hpp"

namespace vigil::sim {
namespace {

using maps::PixelClass;
using maps::Vec3;

constexpr double kDeg = M_PI / 180.0;
const cv::Vec3f kHorizonSky(230, 215, 200);  // BGR
const cv::Vec3f kZenithSky(210, 150, 110);
const cv::Vec3f kWater(95, 75, 55);
const cv::Vec3f kForest(40, 80, 50);
const cv::Vec3f kGrass(60, 125, 115);
const cv::Vec3f kRock(120, 125, 130);
const cv::Vec3f kSmoke(215, 205, 200);  // bluish white (ALGORITHMS.md E.1)
const cv::Vec3f kCloud(240, 236, 235);
constexpr double kVisibleOpacity = 0.05;  // membership 1 from this opacity on (E.1)
constexpr double kRiseTimeS = 60.0;  // our choice: an incipient plume stops rising after ~1 min

// Rec. 601 luma of a BGR colour.
double luma(const cv::Vec3f& bgr) {
  return 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2];
}

double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

Vec3 sun_vector(const SceneSpec& s) {
  const double az = s.sun_azimuth_deg * kDeg, el = s.sun_elevation_deg * kDeg;
  return {std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
}

}  // namespace

double SceneRenderer::frontal_area_m2(const PlumeSpec& p, double t_s, std::uint64_t seed) {
  const double age = t_s - p.start_s;
  if (age <= 0) return 0.0;
  // Each second adds the mean rate plus a heavy-tailed burst (a Cauchy-like draw, clipped),
  // so that the growth-rate limits of the detectors are exercised (paper §5: sigma 76.33 m^2/s).
  double area = 0;
  const int whole = int(age);
  for (int s = 0; s <= whole; ++s) {
    const double fraction = s < whole ? 1.0 : age - whole;
    const double u = maps::uniform(seed ^ 0x51ed, std::uint64_t(s));
    const double burst = std::clamp(std::tan(M_PI * (u - 0.5)), -3.0, 3.0);
    area += fraction * std::max(0.0, p.growth_m2_s + p.burst_sigma_m2_s * burst);
  }
  return std::max(area, 1.0);
}

SceneRenderer::SceneRenderer(const maps::Camera& camera, const maps::PresetMaps& maps,
                             const maps::SiteTerrain& terrain, SceneSpec spec)
    : camera_(camera), maps_(maps), terrain_(terrain), spec_(std::move(spec)) {
  const int w = maps.width_px, h = maps.height_px;
  background_.create(h, w);
  haze_.create(h, w);
  const double beta = 3.912 / spec_.visibility_m;
  const Vec3 sun = sun_vector(spec_);
  const auto& raw = terrain.model.raw();
  const double d = raw.grid.spacing_m;
  const Vec3 origin = camera.position_enu_m();
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = maps.index(u, v);
      const Vec3 ray = camera.ray_direction(u, v);
      const double up = std::clamp(ray.z() * 4.0, 0.0, 1.0);
      const cv::Vec3f sky = kHorizonSky * float(1 - up) + kZenithSky * float(up);
      const PixelClass c = maps.pixel_class[i];
      if (c == PixelClass::sky) {
        background_(v, u) = sky;
        haze_(v, u) = 1.0f;
        continue;
      }
      const double distance = c == PixelClass::beyond ? 60000.0 : double(maps.distance_m[i]);
      const float haze = float(1.0 - std::exp(-beta * distance));
      haze_(v, u) = haze;
      if (c == PixelClass::beyond) {
        background_(v, u) = kHorizonSky * 0.92f;
        continue;
      }
      const Vec3 p = origin + distance * ray;
      const double dzde =
          (raw.bilinear(p.x() + d, p.y()) - raw.bilinear(p.x() - d, p.y())) / (2 * d);
      const double dzdn =
          (raw.bilinear(p.x(), p.y() + d) - raw.bilinear(p.x(), p.y() - d)) / (2 * d);
      const Vec3 normal =
          Vec3(-(std::isfinite(dzde) ? dzde : 0), -(std::isfinite(dzdn) ? dzdn : 0), 1)
              .normalized();
      const double shade = 0.35 + 0.65 * std::max(0.0, normal.dot(sun));
      cv::Vec3f albedo = kWater;
      if (c == PixelClass::terrain) {
        const double slope = std::acos(std::clamp(normal.z(), -1.0, 1.0)) / kDeg;
        const double elevation = maps.elevation_m[i];
        albedo = elevation > 1250 || slope > 38 ? kRock : slope < 6 ? kGrass : kForest;
        albedo *= float(0.85 +
                        0.3 * (0.5 + 0.5 * maps::fbm(spec_.seed + 3, p.x() / 700, p.y() / 700, 3)));
      }
      const cv::Vec3f lit = albedo * float(c == PixelClass::water ? 0.9 : shade) * 1.6f;
      background_(v, u) = lit * (1 - haze) + kHorizonSky * haze;  // Koschmieder (E.1)
    }
  }
}

std::optional<cv::Point2d> SceneRenderer::project_source(const PlumeSpec& p) const {
  const double s = std::hypot(p.east_m, p.north_m);
  const double z = terrain_.model.raw().bilinear(p.east_m, p.north_m) -
                   terrain_.model.earth().apparent_drop_m(s);
  const auto px = camera_.project(Vec3(p.east_m, p.north_m, z));
  if (!px) return std::nullopt;
  return cv::Point2d(px->x(), px->y());
}

SimFrame SceneRenderer::render(double t) const {
  const int w = maps_.width_px, h = maps_.height_px;
  const std::uint64_t seed = spec_.seed;
  const auto frame_index = std::uint64_t(std::llround(t * 1000));
  const auto has = [&](Distractor d) {
    return std::find(spec_.distractors.begin(), spec_.distractors.end(), d) !=
           spec_.distractors.end();
  };
  cv::Mat3f img = background_.clone();
  const Vec3 origin = camera_.position_enu_m();

  // Distractors on the scene itself.
  if (has(Distractor::vegetation_sway)) {
    // Near vegetation (< 300 m) sways horizontally by up to 1.5 px at 0.5-1.5 Hz and flickers.
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const std::size_t i = maps_.index(u, v);
        if (maps_.pixel_class[i] != PixelClass::terrain || !(maps_.distance_m[i] < 300.0)) continue;
        const double phase = maps::value_noise(seed + 7, u / 9.0, v / 9.0) * 6.0;
        const double shift =
            1.5 * std::sin(2 * M_PI * 0.8 * t + phase) * (300.0 - maps_.distance_m[i]) / 300.0;
        const int u2 = std::clamp(int(std::lround(u + shift)), 0, w - 1);
        img(v, u) =
            background_(v, u2) * float(1.0 + 0.03 * std::sin(2 * M_PI * 1.3 * t + 2 * phase));
      }
  }
  const double wind = spec_.cloud_speed_m_s * t;
  if (has(Distractor::clouds) || has(Distractor::cloud_shadows)) {
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const std::size_t i = maps_.index(u, v);
        const PixelClass c = maps_.pixel_class[i];
        if (c == PixelClass::sky && has(Distractor::clouds)) {
          const Vec3 ray = camera_.ray_direction(u, v);
          if (ray.z() < 0.005) continue;
          const Vec3 p = origin + ray * (2500.0 / ray.z());  // a cloud deck 2.5 km up
          const double n = maps::fbm(seed + 11, (p.x() - wind) / 3000, p.y() / 3000 + t * 0.002, 4);
          const double density = smoothstep(0.05, 0.45, n) * 0.85;
          img(v, u) = img(v, u) * float(1 - density) + kCloud * float(density);
        } else if ((c == PixelClass::terrain || c == PixelClass::water) &&
                   has(Distractor::cloud_shadows)) {
          const Vec3 p = origin + double(maps_.distance_m[i]) * camera_.ray_direction(u, v);
          const double n = maps::fbm(seed + 11, (p.x() - wind) / 3000, p.y() / 3000 + t * 0.002, 4);
          const double shadow = 0.35 * smoothstep(0.05, 0.45, n) * (1.0 - haze_(v, u));
          img(v, u) *= float(1 - shadow);
        }
      }
  }
  if (has(Distractor::water_glitter)) {
    for (std::size_t i = 0; i < maps_.pixel_class.size(); ++i)
      if (maps_.pixel_class[i] == PixelClass::water && maps::uniform(seed + frame_index, i) < 0.002)
        img(int(i) / w, int(i) % w) = cv::Vec3f(245, 250, 252);
  }

  // Smoke plumes: puffs emitted every second, rising and drifting, splatted as soft discs where
  // the terrain in front of them does not hide them.
  cv::Mat1f transparency(h, w, 1.0f);
  SimFrame frame;
  // The scene without smoke, for the smoke's apparent contrast.
  const cv::Mat3f without_smoke = spec_.plumes.empty() ? cv::Mat3f() : img.clone();
  const double fx = camera_.intrinsics().fx_px;
  const double beta = 3.912 / spec_.visibility_m;
  for (std::size_t k = 0; k < spec_.plumes.size(); ++k) {
    const PlumeSpec& p = spec_.plumes[k];
    const double age = t - p.start_s;
    if (age <= 0) continue;
    const double area = frontal_area_m2(p, t, seed + k);
    const int puffs = int(age) + 1;
    double weight_sum = 0;
    for (int j = 0; j < puffs; ++j)
      weight_sum += (age - j) + 1.0;
    const double base = std::sqrt(area / (M_PI * weight_sum));
    const double s = std::hypot(p.east_m, p.north_m);
    const Vec3 source(p.east_m, p.north_m,
                      terrain_.model.raw().bilinear(p.east_m, p.north_m) -
                          terrain_.model.earth().apparent_drop_m(s));
    const double source_distance = (source - origin).norm();
    bool seen = false;
    cv::Mat1f plume_transparency(h, w, 1.0f);
    for (int j = 0; j < puffs; ++j) {
      const double a = age - j;
      const double radius = base * std::sqrt(a + 1.0);
      const double jitter_e = 3.0 * maps::value_noise(seed + 17 + k, j * 0.37, t * 0.3);
      // Buoyant rise slows as the puff mixes with the air: it levels off after about a minute.
      const double rise = p.rise_m_s * kRiseTimeS * (1.0 - std::exp(-a / kRiseTimeS));
      const Vec3 centre =
          source + Vec3(p.wind_east_m_s * a + jitter_e, p.wind_north_m_s * a, rise + radius);
      const Vec3 cam = camera_.to_camera(centre);
      if (cam.z() <= 1.0) continue;
      const auto px = camera_.project(centre);
      if (!px) continue;
      const double rho = std::max(0.6, radius * fx / cam.z());
      const double puff_distance = (centre - origin).norm();
      const int u0 = std::max(0, int(px->x() - 2.5 * rho)),
                u1 = std::min(w - 1, int(px->x() + 2.5 * rho) + 1);
      const int v0 = std::max(0, int(px->y() - 2.5 * rho)),
                v1 = std::min(h - 1, int(px->y() + 2.5 * rho) + 1);
      const double sigma = rho / 1.4;
      for (int v = v0; v <= v1; ++v)
        for (int u = u0; u <= u1; ++u) {
          const std::size_t i = maps_.index(u, v);
          const PixelClass c = maps_.pixel_class[i];
          if ((c == PixelClass::terrain || c == PixelClass::water) &&
              maps_.distance_m[i] < puff_distance)
            continue;
          const double dd = (u - px->x()) * (u - px->x()) + (v - px->y()) * (v - px->y());
          const double turbulence =
              0.75 + 0.25 * maps::value_noise(seed + 23 + k, u / 4.0 + t, v / 4.0);
          const double alpha =
              std::min(0.95, p.opacity * std::exp(-0.5 * dd / (sigma * sigma)) * turbulence);
          plume_transparency(v, u) *= float(1.0 - alpha);
        }
    }
    // Composite this plume: its colour through the haze of its own distance (E.1).
    const float haze = float(1.0 - std::exp(-beta * source_distance));
    const cv::Vec3f colour = kSmoke * (1 - haze) + kHorizonSky * haze;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const float alpha = 1.0f - plume_transparency(v, u);
        if (alpha <= 0.0f) continue;
        img(v, u) = img(v, u) * (1 - alpha) + colour * alpha;
        transparency(v, u) *= 1.0f - alpha;
        if (alpha >= kVisibleOpacity * 0.5) seen = true;
      }
    if (seen)
      frame.smoke_distance_m = std::min(frame.smoke_distance_m.value_or(1e300), source_distance);
  }
  frame.smoke_mask.create(h, w);
  int members = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double alpha = 1.0 - transparency(v, u);
      const auto mu = std::uint8_t(std::lround(255 * std::min(1.0, alpha / kVisibleOpacity)));
      frame.smoke_mask(v, u) = mu;
      if (mu < 128) continue;
      ++members;
      const double y0 = std::max(luma(without_smoke(v, u)), 1.0);
      frame.smoke_contrast = std::max(frame.smoke_contrast, std::abs(luma(img(v, u)) - y0) / y0);
    }
  frame.smoke = members > 0;

  if (!frame.smoke) frame.smoke_distance_m.reset();

  // Camera: illumination and exposure, sensor noise, mast shake.
  double gain = 1.0;
  if (has(Distractor::illumination_ramp))
    gain *= std::clamp(1.0 + spec_.illumination_ramp_per_s * t, 0.4, 1.6);
  if (has(Distractor::auto_exposure)) {
    const double u = maps::uniform(seed + 31, std::uint64_t(t / 20.0));
    gain *= 1.0 + 0.15 * (u - 0.5);  // a step of up to +-7.5 % every 20 s
  }
  cv::Mat3b out(h, w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::uint64_t n = std::uint64_t(v) * w + u;
      const double noise = spec_.noise_sigma_dn * 1.7320508 *
                           (maps::uniform(seed + frame_index * 2654435761ULL, n) * 2.0 - 1.0);
      const cv::Vec3f c = img(v, u) * float(gain);
      out(v, u) =
          cv::Vec3b(cv::saturate_cast<uchar>(c[0] + noise), cv::saturate_cast<uchar>(c[1] + noise),
                    cv::saturate_cast<uchar>(c[2] + noise));
    }
  if (has(Distractor::mast_shake)) {
    const double dx = 2.0 * maps::uniform(seed + 41, frame_index) - 1.0;
    const double dy = 2.0 * maps::uniform(seed + 43, frame_index) - 1.0;
    const cv::Matx23d shift(1, 0, dx, 0, 1, dy);
    frame.shake_px = {dx, dy};
    cv::warpAffine(out, out, shift, out.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::warpAffine(frame.smoke_mask, frame.smoke_mask, shift, out.size(), cv::INTER_LINEAR,
                   cv::BORDER_CONSTANT);
  }
  frame.image = out;
  return frame;
}

}  // namespace vigil::sim
