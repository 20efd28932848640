// Geodesy against GeographicLib's own independent classes.
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "vigil/maps/geodesy.hpp"
#include "vigil/maps/height_field.hpp"

using namespace vigil::maps;

TEST_CASE("the local frame measures geodesic distance and true azimuth", "[geodesy]") {
  const LocalFrame frame(47.5065, 9.7802);
  const auto& geod = GeographicLib::Geodesic::WGS84();
  for (double azimuth : {0.0, 45.0, 123.0, 250.0})
    for (double distance : {100.0, 5000.0, 39000.0}) {
      double lat, lon;
      geod.Direct(47.5065, 9.7802, azimuth, distance, lat, lon);
      const auto en = frame.forward(lat, lon);
      CHECK(en.norm() == Approx(distance).epsilon(1e-9));
      CHECK(std::atan2(en.x(), en.y()) * 180 / M_PI ==
            Approx(azimuth > 180 ? azimuth - 360 : azimuth).margin(1e-7));
      const auto back = frame.reverse(en.x(), en.y());
      CHECK(back.x() == Approx(lat).margin(1e-10));
      CHECK(back.y() == Approx(lon).margin(1e-10));
    }
}

TEST_CASE("the lattice interpolates the frame's geodetic coordinates to millimetres", "[geodesy]") {
  const LocalFrame frame(43.5, 16.4);
  const GridSpec grid{-40000, -40000, 60.0, 1335, 1335};
  const GridLattice lattice(grid, 8, [&](double e, double n) { return frame.reverse(e, n); });
  double worst_m = 0;
  for (double e = -39990; e < 40000; e += 1237.7)
    for (double n = -39990; n < 40000; n += 911.3) {
      const auto exact = frame.reverse(e, n), approx = lattice.at(e, n);
      const double dn = (approx.x() - exact.x()) * 111000,
                   de = (approx.y() - exact.y()) * 111000 * std::cos(0.76);
      worst_m = std::max(worst_m, std::hypot(dn, de));
    }
  CHECK(worst_m < 0.01);
}

TEST_CASE("curvature drop matches the effective radius and the ECEF chord", "[geodesy]") {
  EarthModel earth;
  earth.radius_m = 6371000;
  earth.refraction_k = 0.13;
  // ALGORITHMS.md C.2: 10 km -> 6.8 m, 40 km -> 109 m.
  CHECK(earth.apparent_drop_m(10000) == Approx(6.83).margin(0.01));
  CHECK(earth.apparent_drop_m(40000) == Approx(109.3).margin(0.1));
  EarthModel flat = earth;
  flat.curvature = false;
  CHECK(flat.apparent_drop_m(40000) == 0.0);
  // The chord between two points on the ellipsoid 30 km apart is a little shorter than the
  // geodesic (by s^3 / (24 R^2) = 0.03 m); raised 400 m, longer by the factor (R + h) / R.
  double lat2, lon2;
  GeographicLib::Geodesic::WGS84().Direct(47.5, 9.8, 260, 30000, lat2, lon2);
  const double chord = chord_distance_m({47.5, 9.8, 0}, {lat2, lon2, 0});
  CHECK(chord == Approx(30000 - 0.028).margin(0.01));
  CHECK(chord_distance_m({47.5, 9.8, 400}, {lat2, lon2, 400}) ==
        Approx(30000 * (1 + 400 / 6.37e6)).margin(0.05));
}

TEST_CASE("Gaussian radius of WGS84 at 45 degrees", "[geodesy]") {
  CHECK(gaussian_radius_m(45.0) ==
        Approx(6378137.0 * std::sqrt(1 - 0.00669438) / (1 - 0.00669438 * 0.5)).epsilon(1e-9));
}
