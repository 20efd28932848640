#include "vigil/maps/geodesy.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <numbers>

namespace vigil::maps {

double gaussian_radius_m(double lat_deg) {
  const double a = GeographicLib::Constants::WGS84_a();
  const double f = GeographicLib::Constants::WGS84_f();
  const double e2 = f * (2.0 - f);
  const double s = std::sin(lat_deg * std::numbers::pi / 180.0);
  const double w2 = 1.0 - e2 * s * s;
  const double meridional = a * (1.0 - e2) / std::pow(w2, 1.5);
  const double normal = a / std::sqrt(w2);
  return std::sqrt(meridional * normal);
}

LocalFrame::LocalFrame(double origin_lat_deg, double origin_lon_deg)
    : lat0_(origin_lat_deg), lon0_(origin_lon_deg), projection_(GeographicLib::Geodesic::WGS84()) {}

Eigen::Vector2d LocalFrame::forward(double lat_deg, double lon_deg) const {
  double east, north, azimuth, scale;
  projection_.Forward(lat0_, lon0_, lat_deg, lon_deg, east, north, azimuth, scale);
  return {east, north};
}

Eigen::Vector2d LocalFrame::reverse(double east_m, double north_m) const {
  double lat, lon, azimuth, scale;
  projection_.Reverse(lat0_, lon0_, east_m, north_m, lat, lon, azimuth, scale);
  return {lat, lon};
}

double chord_distance_m(const GeoPoint& a, const GeoPoint& b) {
  const auto& earth = GeographicLib::Geocentric::WGS84();
  double ax, ay, az, bx, by, bz;
  earth.Forward(a.lat_deg, a.lon_deg, a.height_m, ax, ay, az);
  earth.Forward(b.lat_deg, b.lon_deg, b.height_m, bx, by, bz);
  return std::sqrt((ax - bx) * (ax - bx) + (ay - by) * (ay - by) + (az - bz) * (az - bz));
}

}  // namespace vigil::maps
