#pragma once
// WGS84 geodesy around a camera (GeographicLib) and the earth-curvature / refraction model.
// Geometry is metric: every map is computed in a camera-centred local frame, never in
// Web-Mercator units (see docs/GEOMETRY.md).

#include <Eigen/Core>
#include <GeographicLib/AzimuthalEquidistant.hpp>
#include <GeographicLib/Geocentric.hpp>

namespace vigil::maps {

struct GeoPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;  // above the DEM's vertical datum
};

// Apparent drop of the earth's surface below the camera's tangent plane at horizontal
// distance s: delta(s) = (1 - k) s^2 / (2 R)  (ALGORITHMS.md C.2). k = 0 is pure geometry.
struct EarthModel {
  double radius_m = 6371000.0;
  double refraction_k = 0.13;
  bool curvature = true;  // false: flat earth (analytic tests, small scenes)

  double apparent_drop_m(double horizontal_m) const {
    return curvature ? (1.0 - refraction_k) * horizontal_m * horizontal_m / (2.0 * radius_m) : 0.0;
  }
  double geometric_drop_m(double horizontal_m) const {
    return curvature ? horizontal_m * horizontal_m / (2.0 * radius_m) : 0.0;
  }
};

// Gaussian mean radius sqrt(M N) of the WGS84 ellipsoid at a latitude.
double gaussian_radius_m(double lat_deg);

// Azimuthal-equidistant frame centred on the camera: (east, north) in metres, whose distance
// from the origin is the geodesic distance on WGS84 and whose bearing is the true azimuth.
class LocalFrame {
 public:
  LocalFrame(double origin_lat_deg, double origin_lon_deg);
  double origin_lat_deg() const { return lat0_; }
  double origin_lon_deg() const { return lon0_; }
  Eigen::Vector2d forward(double lat_deg, double lon_deg) const;
  Eigen::Vector2d reverse(double east_m, double north_m) const;  // (lat_deg, lon_deg)

 private:
  double lat0_, lon0_;
  GeographicLib::AzimuthalEquidistant projection_;
};

// Straight-line (chord) distance between two geodetic points, via ECEF.
double chord_distance_m(const GeoPoint& a, const GeoPoint& b);

}  // namespace vigil::maps
