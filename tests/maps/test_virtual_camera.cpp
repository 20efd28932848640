// The paper's virtual (OpenGL) camera, Eq. (5)-(12).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "vigil/maps/virtual_camera.hpp"

using namespace vigil::maps;

TEST_CASE("the paper's camera gives the fovy, aspect, x0, y0 of Eq. (9)-(12)", "[virtual_camera]") {
  Intrinsics k{1200, 676, 1423.0, 1423.0, 600.0, 338.0, {}};
  const VirtualCamera v = virtual_from_pinhole(k);
  // fovy = 2 acot(2 fy / height) = 2 atan(338 / 1423)
  CHECK(v.fovy_deg == Approx(26.7232954).epsilon(1e-6));
  CHECK(v.aspect == Approx(1200.0 / 676.0));
  CHECK(v.x0_px == 0.0);
  CHECK(v.y0_px == 0.0);
}

TEST_CASE("an off-centre principal point moves the viewport", "[virtual_camera]") {
  Intrinsics k{1200, 676, 1500.0, 1400.0, 610.0, 330.0, {}};
  const VirtualCamera v = virtual_from_pinhole(k);
  CHECK(v.x0_px == 10.0);  // u0 - width/2
  CHECK(v.y0_px == 8.0);   // height/2 - v0
  CHECK(v.aspect == Approx((1200.0 / 676.0) * (1400.0 / 1500.0)));
}

TEST_CASE("pinhole -> virtual -> pinhole round-trips", "[virtual_camera]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> f(300, 5000), c(-50, 50);
  for (int i = 0; i < 100; ++i) {
    Intrinsics k{1920, 1080, f(rng), f(rng), 960 + c(rng), 540 + c(rng), {}};
    const Intrinsics back = pinhole_from_virtual(virtual_from_pinhole(k));
    CHECK(back.fx_px == Approx(k.fx_px).epsilon(1e-12));
    CHECK(back.fy_px == Approx(k.fy_px).epsilon(1e-12));
    CHECK(back.cx_px == Approx(k.cx_px).epsilon(1e-12));
    CHECK(back.cy_px == Approx(k.cy_px).epsilon(1e-12));
  }
}

TEST_CASE("projection through Eq. (5)-(6) equals the pinhole Eq. (3)-(4)", "[virtual_camera]") {
  Intrinsics k{1200, 676, 1450.0, 1420.0, 590.0, 345.0, {}};
  const VirtualCamera v = virtual_from_pinhole(k, 0.5, 50000.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-0.3, 0.3), z(10, 40000);
  for (int i = 0; i < 200; ++i) {
    const double zc = z(rng), xc = xy(rng) * zc, yc = xy(rng) * zc;  // pinhole camera frame: y down
    const auto gl = project_eye_gl(v, Vec3(xc, -yc, -zc));  // OpenGL eye: y up, looking down -z
    REQUIRE(gl.has_value());
    CHECK(gl->x() == Approx(k.fx_px * xc / zc + k.cx_px).margin(1e-6));
    CHECK(gl->y() == Approx(k.fy_px * yc / zc + k.cy_px).margin(1e-6));
  }
  CHECK_FALSE(project_eye_gl(v, Vec3(0, 0, 10)).has_value());  // behind the OpenGL camera
}

TEST_CASE("Eq. (5) maps the near and far planes to NDC -1 and +1", "[virtual_camera]") {
  Intrinsics k{1200, 676, 1423.0, 1423.0, 600.0, 338.0, {}};
  const VirtualCamera v = virtual_from_pinhole(k, 2.0, 1000.0);
  const Eigen::Matrix4d p = projection_matrix(v);
  const Eigen::Vector4d near_clip = p * Eigen::Vector4d(0, 0, -2.0, 1);
  const Eigen::Vector4d far_clip = p * Eigen::Vector4d(0, 0, -1000.0, 1);
  CHECK(near_clip.z() / near_clip.w() == Approx(-1.0));
  CHECK(far_clip.z() / far_clip.w() == Approx(1.0));
}
