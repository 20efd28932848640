#include "vigil/maps/virtual_camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace vigil::maps {
namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
}

VirtualCamera virtual_from_pinhole(const Intrinsics& k, double z_near_m, double z_far_m) {
  VirtualCamera v;
  v.width_px = k.width_px;
  v.height_px = k.height_px;
  v.x0_px = k.cx_px - k.width_px / 2.0;   // Eq. (9)
  v.y0_px = k.height_px / 2.0 - k.cy_px;  // Eq. (10)
  v.fovy_deg =
      2.0 * std::atan(k.height_px / (2.0 * k.fy_px)) * kDegPerRad;      // Eq. (11): 2 acot(2fy/h)
  v.aspect = (double(k.width_px) / k.height_px) * (k.fy_px / k.fx_px);  // Eq. (12)
  v.z_near_m = z_near_m;
  v.z_far_m = z_far_m;
  return v;
}

Intrinsics pinhole_from_virtual(const VirtualCamera& v) {
  Intrinsics k;
  k.width_px = v.width_px;
  k.height_px = v.height_px;
  k.cx_px = v.x0_px + v.width_px / 2.0;                                     // Eq. (9)
  k.cy_px = v.height_px / 2.0 - v.y0_px;                                    // Eq. (10)
  k.fy_px = v.height_px / (2.0 * std::tan(v.fovy_deg / kDegPerRad / 2.0));  // Eq. (11)
  k.fx_px = (double(v.width_px) / v.height_px) * k.fy_px / v.aspect;        // Eq. (12)
  return k;
}

Eigen::Matrix4d projection_matrix(const VirtualCamera& v) {
  const double cot_half_fovy = 1.0 / std::tan(v.fovy_deg / kDegPerRad / 2.0);
  const double n = v.z_near_m, f = v.z_far_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = cot_half_fovy / v.aspect;
  p(1, 1) = cot_half_fovy;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2.0 * f * n / (n - f);
  p(3, 2) = -1.0;
  return p;
}

std::optional<Vec2> project_eye_gl(const VirtualCamera& v, const Vec3& eye_gl) {
  const Eigen::Vector4d clip = projection_matrix(v) * eye_gl.homogeneous();
  if (!(clip.w() > 0.0)) return std::nullopt;
  const double ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
  // Eq. (6): window coordinates, origin at the viewport's lower-left corner (x0, y0).
  const double window_x = v.width_px / 2.0 * ndc_x + (v.width_px / 2.0 + v.x0_px);
  const double window_y = v.height_px / 2.0 * ndc_y + (v.height_px / 2.0 + v.y0_px);
  return Vec2(window_x, v.height_px - window_y);
}

}  // namespace vigil::maps
