#pragma once
// The paper's virtual (OpenGL) camera, §3.2: perspective projection (Eq. 5), viewport (Eq. 6),
// screen coordinates (Eq. 7-8) and the conversions to and from the pinhole intrinsics (Eq. 9-12).

#include <Eigen/Core>
#include <optional>

#include "vigil/maps/camera.hpp"

namespace vigil::maps {

struct VirtualCamera {
  double fovy_deg = 0.0;  // vertical field of view
  double aspect = 0.0;    // Eq. (12): (width / height) * (fy / fx)
  double x0_px = 0.0;     // viewport lower-left corner, Eq. (9)
  double y0_px = 0.0;     // Eq. (10)
  int width_px = 0;
  int height_px = 0;
  double z_near_m = 1.0;
  double z_far_m = 100000.0;
};

// Eq. (9)-(12), pinhole -> OpenGL. Distortion has no OpenGL counterpart and is ignored.
VirtualCamera virtual_from_pinhole(const Intrinsics& intrinsics, double z_near_m = 1.0,
                                   double z_far_m = 100000.0);
// Eq. (9)-(12), OpenGL -> pinhole (no distortion).
Intrinsics pinhole_from_virtual(const VirtualCamera& camera);

// Eq. (5).
Eigen::Matrix4d projection_matrix(const VirtualCamera& camera);

// Projects an eye-space point in OpenGL's convention (x right, y up, looking down -z) through
// Eq. (5) and the viewport of Eq. (6), then flips the window's bottom-up y into the image's
// top-down v (the orientation difference the paper resolves with Eq. 9-10). The paper treats
// window and image coordinates as continuous; so do we. nullopt behind the camera.
std::optional<Vec2> project_eye_gl(const VirtualCamera& camera, const Vec3& eye_gl);

}  // namespace vigil::maps
