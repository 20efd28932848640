#include "vigil/maps/camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace vigil::maps {
namespace {
double radians(double deg) {
  return deg * std::numbers::pi / 180.0;
}
}  // namespace

Mat3 world_to_camera_rotation(const Orientation& o) {
  const double pan = radians(o.pan_deg), tilt = radians(o.tilt_deg), roll = radians(o.roll_deg);
  const Vec3 forward(std::sin(pan) * std::cos(tilt), std::cos(pan) * std::cos(tilt),
                     std::sin(tilt));
  const Vec3 right0(std::cos(pan), -std::sin(pan), 0.0);
  const Vec3 up0 = right0.cross(forward);
  // Rolling the camera clockwise (seen from behind) turns its right axis towards its down axis.
  const Vec3 right = std::cos(roll) * right0 - std::sin(roll) * up0;
  const Vec3 up = std::sin(roll) * right0 + std::cos(roll) * up0;
  Mat3 r;
  r.row(0) = right.transpose();
  r.row(1) = -up.transpose();
  r.row(2) = forward.transpose();
  return r;
}

Vec2 distort_normalized(const Distortion& d, const Vec2& p) {
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

Vec2 undistort_normalized(const Distortion& d, const Vec2& target) {
  if (d.is_zero()) return target;
  Vec2 p = target;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Vec2 residual = distort_normalized(d, p) - target;
    if (residual.norm() < 1e-15) break;
    // Numerical Jacobian: the model is smooth and cheap, and this keeps one formula to trust.
    constexpr double h = 1e-7;
    Eigen::Matrix2d jacobian;
    jacobian.col(0) =
        (distort_normalized(d, p + Vec2(h, 0)) - distort_normalized(d, p - Vec2(h, 0))) / (2 * h);
    jacobian.col(1) =
        (distort_normalized(d, p + Vec2(0, h)) - distort_normalized(d, p - Vec2(0, h))) / (2 * h);
    p -= jacobian.inverse() * residual;
  }
  return p;
}

Camera::Camera(const Intrinsics& intrinsics, const Orientation& orientation,
               const Vec3& position_enu_m)
    : intrinsics_(intrinsics),
      orientation_(orientation),
      position_(position_enu_m),
      rotation_(world_to_camera_rotation(orientation)) {
  if (intrinsics.width_px <= 0 || intrinsics.height_px <= 0)
    throw std::invalid_argument("camera image size must be positive");
  if (!(intrinsics.fx_px > 0.0) || !(intrinsics.fy_px > 0.0))
    throw std::invalid_argument("camera focal lengths must be positive");
}

std::optional<Vec2> Camera::project(const Vec3& world_enu_m) const {
  const Vec3 c = to_camera(world_enu_m);
  if (!(c.z() > 0.0)) return std::nullopt;
  const Vec2 distorted =
      distort_normalized(intrinsics_.distortion, Vec2(c.x() / c.z(), c.y() / c.z()));
  // Eq. (3)-(4) of the paper, after distortion.
  return Vec2(intrinsics_.fx_px * distorted.x() + intrinsics_.cx_px,
              intrinsics_.fy_px * distorted.y() + intrinsics_.cy_px);
}

Vec3 Camera::ray_direction(double u_px, double v_px) const {
  const Vec2 distorted((u_px - intrinsics_.cx_px) / intrinsics_.fx_px,
                       (v_px - intrinsics_.cy_px) / intrinsics_.fy_px);
  const Vec2 n = undistort_normalized(intrinsics_.distortion, distorted);
  return (rotation_.transpose() * Vec3(n.x(), n.y(), 1.0)).normalized();
}

}  // namespace vigil::maps
