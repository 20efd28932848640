#include "vigil/maps/site_terrain.hpp"

#include <cmath>

namespace vigil::maps {

bool SiteTerrain::is_water(double east_m, double north_m) const {
  if (water.empty()) return false;
  const GridSpec& g = model.raw().grid;
  const long c = std::lround(g.col_of(east_m)), r = std::lround(g.row_of(north_m));
  if (c < 0 || r < 0 || c >= g.cols || r >= g.rows) return false;
  return water[std::size_t(r) * g.cols + std::size_t(c)] != 0;
}

SiteTerrain make_site_terrain(double lat_deg, double lon_deg, HeightField raw,
                              const EarthModel& earth, std::string dem_source) {
  LocalFrame frame(lat_deg, lon_deg);
  const GridSpec grid = raw.grid;
  GridLattice geodetic(grid, 8, [&frame](double e, double n) { return frame.reverse(e, n); });
  return SiteTerrain{
      frame, TerrainModel(std::move(raw), earth), std::move(geodetic), {}, std::move(dem_source)};
}

}  // namespace vigil::maps
