// The camera model against OpenCV's cv::projectPoints, and its angle conventions.
#include <catch2/catch.hpp>
#include <opencv2/calib3d.hpp>
#include <random>

#include "vigil/maps/camera.hpp"

using namespace vigil::maps;

namespace {

Intrinsics paper_camera() {
  Intrinsics k;
  k.width_px = 1200;
  k.height_px = 676;
  k.fx_px = 1423.0;
  k.fy_px = 1423.0;
  k.cx_px = 600.0;
  k.cy_px = 338.0;
  return k;
}

// Projects with OpenCV from our rotation and position, as an independent reference.
cv::Point2d opencv_project(const Camera& cam, const Vec3& world) {
  const Mat3& r = cam.world_to_camera();
  cv::Mat rotation(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      rotation.at<double>(i, j) = r(i, j);
  cv::Mat rvec;
  cv::Rodrigues(rotation, rvec);
  const Vec3 t = -(r * cam.position_enu_m());
  cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
  const auto& k = cam.intrinsics();
  cv::Mat matrix = (cv::Mat_<double>(3, 3) << k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  const auto& d = k.distortion;
  cv::Mat dist = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
  std::vector<cv::Point3d> object{{world.x(), world.y(), world.z()}};
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, rvec, tvec, matrix, dist, image);
  return image[0];
}

void check_against_opencv(const Intrinsics& k) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> angle(-180, 180), tilt(-30, 30), roll(-20, 20),
      offset(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Camera cam(k, {angle(rng), tilt(rng), roll(rng)},
                     Vec3(offset(rng) * 100, offset(rng) * 100, 500));
    // A point in front of the camera, within about the field of view.
    const Vec3 dir = cam.ray_direction(600 + offset(rng) * 500, 338 + offset(rng) * 300);
    const Vec3 world = cam.position_enu_m() + (1000 + 30000 * std::abs(offset(rng))) * dir;
    const auto ours = cam.project(world);
    REQUIRE(ours.has_value());
    const cv::Point2d ref = opencv_project(cam, world);
    CHECK(ours->x() == Approx(ref.x).margin(1e-6));
    CHECK(ours->y() == Approx(ref.y).margin(1e-6));
  }
}

}  // namespace

TEST_CASE("projection matches cv::projectPoints without distortion", "[camera]") {
  check_against_opencv(paper_camera());
}

TEST_CASE("projection matches cv::projectPoints with distortion", "[camera]") {
  Intrinsics k = paper_camera();
  k.distortion = {-0.12, 0.05, 0.001, -0.0008, -0.01};
  check_against_opencv(k);
}

TEST_CASE("ray_direction inverts project, distortion included", "[camera]") {
  Intrinsics k = paper_camera();
  k.distortion = {-0.2, 0.08, 0.002, 0.001, 0.0};
  const Camera cam(k, {250.0, -2.0, 3.0}, Vec3(0, 0, 1072));
  for (double u : {0.0, 17.5, 600.0, 1199.0})
    for (double v : {0.0, 338.0, 675.0}) {
      const auto p = cam.project(cam.position_enu_m() + 5000.0 * cam.ray_direction(u, v));
      REQUIRE(p.has_value());
      CHECK(p->x() == Approx(u).margin(1e-7));
      CHECK(p->y() == Approx(v).margin(1e-7));
    }
}

TEST_CASE("pan is the azimuth clockwise from north, tilt the elevation", "[camera]") {
  const Camera east(paper_camera(), {90.0, 0.0, 0.0}, Vec3::Zero());
  CHECK(east.forward().x() == Approx(1.0));
  CHECK(east.forward().y() == Approx(0.0).margin(1e-12));
  const Camera down(paper_camera(), {0.0, -90.0, 0.0}, Vec3::Zero());
  CHECK(down.forward().z() == Approx(-1.0));
  const Camera north_up(paper_camera(), {0.0, 10.0, 0.0}, Vec3::Zero());
  CHECK(north_up.forward().z() == Approx(std::sin(10.0 * M_PI / 180)));
  // A point east of the axis (camera looking north) is right of the image centre.
  const auto right = Camera(paper_camera(), {0, 0, 0}, Vec3::Zero()).project(Vec3(10, 1000, 0));
  CHECK(right->x() > 600.0);
  // Above the axis is up in the image (smaller v).
  const auto up = Camera(paper_camera(), {0, 0, 0}, Vec3::Zero()).project(Vec3(0, 1000, 10));
  CHECK(up->y() < 338.0);
}

TEST_CASE("roll is clockwise as seen from behind the camera", "[camera]") {
  // Rolling the camera clockwise turns the world counter-clockwise in the image:
  // a point straight above the axis moves to the left of the centre.
  const Camera rolled(paper_camera(), {0.0, 0.0, 90.0}, Vec3::Zero());
  const auto above = rolled.project(Vec3(0, 1000, 10));
  REQUIRE(above.has_value());
  CHECK(above->x() < 600.0 - 10.0);
  CHECK(above->y() == Approx(338.0).margin(1e-9));
}

TEST_CASE("points behind the camera do not project", "[camera]") {
  const Camera cam(paper_camera(), {0.0, 0.0, 0.0}, Vec3::Zero());
  CHECK_FALSE(cam.project(Vec3(0, -100, 0)).has_value());
}

TEST_CASE("invalid intrinsics are refused", "[camera]") {
  Intrinsics k = paper_camera();
  k.fx_px = 0.0;
  CHECK_THROWS_AS(Camera(k, {}, Vec3::Zero()), std::invalid_argument);
  k = paper_camera();
  k.width_px = 0;
  CHECK_THROWS_AS(Camera(k, {}, Vec3::Zero()), std::invalid_argument);
}
