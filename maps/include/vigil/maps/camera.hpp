#pragma once
// Pinhole camera with OpenCV's distortion model, placed at a mast in a local East-North-Up
// frame (paper §3.2, Eq. 1-4). Pixel convention: (u, v) from the top-left, u right, v down;
// the centre of pixel (u, v) is at (u, v), as in OpenCV.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace vigil::maps {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// OpenCV's 5-parameter model (k1 k2 p1 p2 k3), applied to normalised image coordinates.
struct Distortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  bool is_zero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
};

struct Intrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  Distortion distortion;
};

// Angles as in DESIGN.md: pan = azimuth of the optical axis clockwise from true north, tilt =
// its elevation (negative looks down), roll positive clockwise as seen from behind the camera.
struct Orientation {
  double pan_deg = 0.0;
  double tilt_deg = 0.0;
  double roll_deg = 0.0;
};

// Rows are the camera axes (x right, y down, z forward) expressed in ENU: camera = R * world.
Mat3 world_to_camera_rotation(const Orientation& orientation);

Vec2 distort_normalized(const Distortion& d, const Vec2& undistorted);
// Inverse of distort_normalized by Newton iteration (to ~1e-14); exact when d is zero.
Vec2 undistort_normalized(const Distortion& d, const Vec2& distorted);

class Camera {
 public:
  // Throws std::invalid_argument on non-positive sizes or focal lengths.
  Camera(const Intrinsics& intrinsics, const Orientation& orientation, const Vec3& position_enu_m);

  const Intrinsics& intrinsics() const { return intrinsics_; }
  const Orientation& orientation() const { return orientation_; }
  const Vec3& position_enu_m() const { return position_; }
  const Mat3& world_to_camera() const { return rotation_; }
  Vec3 forward() const { return rotation_.row(2).transpose(); }

  Vec3 to_camera(const Vec3& world_enu_m) const { return rotation_ * (world_enu_m - position_); }
  // World point to pixel; nullopt when the point is not in front of the camera.
  std::optional<Vec2> project(const Vec3& world_enu_m) const;
  // Unit ENU direction of the ray through the continuous pixel coordinate (u, v).
  Vec3 ray_direction(double u_px, double v_px) const;

 private:
  Intrinsics intrinsics_;
  Orientation orientation_;
  Vec3 position_;
  Mat3 rotation_;
};

}  // namespace vigil::maps
