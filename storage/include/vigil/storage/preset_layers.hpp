#pragma once
// The geometry layers of a preset as stored: names, quantisation and the conversion from and
// to maps::PresetMaps. One place defines them for the host (writing) and the mast (reading).

#include <vector>

#include "vigil/maps/preset_maps.hpp"
#include "vigil/storage/layer_codec.hpp"

namespace vigil::storage {

inline constexpr const char* kGeometryKind = "geometry";

// Quantisation of each geometry layer and its worst-case error (docs/STORAGE.md):
inline constexpr double kLatLonStepDeg = 1e-7;    // <= 0.5e-7 deg, 6 mm on the ground
inline constexpr double kElevationStepM = 0.01;   // <= 5 mm
inline constexpr double kDistanceLogStep = 2e-5;  // <= 0.001 % of the distance
inline constexpr double kCoverageLogStep = 2e-5;  // <= 0.001 % of the coverage

std::vector<Layer> geometry_layers(const maps::PresetMaps& maps);
// Throws StorageError when a layer is missing, of the wrong type or of the wrong size.
// The layers' values are moved into the result.
maps::PresetMaps preset_maps_from_layers(std::vector<Layer> layers);

}  // namespace vigil::storage

#include "vigil/maps/fire_risk.hpp"
#include "vigil/storage/map_store.hpp"

namespace vigil::storage {

// The fire-risk layer of a preset: its own kind, versioned apart from the geometry.
inline constexpr const char* kFireRiskKind = "fri";
inline constexpr double kFireRiskStep = 1e-4;  // FRI in [0, 1]: error <= 5e-5
// The static index of a site, as a site raster.
inline constexpr const char* kStaticRiskRaster = "fri_static";

std::vector<Layer> fire_risk_layers(const std::vector<float>& fri, int width_px, int height_px);
// Throws StorageError when the layer is missing or not of the given size.
std::vector<float> fire_risk_from_layers(std::vector<Layer> layers, int width_px, int height_px);

std::vector<Layer> geo_raster_layers(const maps::GeoRaster& raster);
maps::GeoRaster geo_raster_from_layers(const SiteRasterInfo& info, std::vector<Layer> layers);

}  // namespace vigil::storage
