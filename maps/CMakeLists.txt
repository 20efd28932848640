# vigil_maps: camera model, geodesy, height fields, the ray caster and per-pixel map products.
# Pure computation: no files, no GDAL (that is vigil_maps_gdal, host only).
add_library(vigil_maps
  src/camera.cpp
  src/virtual_camera.cpp
  src/geodesy.cpp
  src/height_field.cpp
  src/terrain_model.cpp
  src/site_terrain.cpp
  src/preset_maps.cpp
  src/noise.cpp
  src/synthetic_terrain.cpp
  src/fwi.cpp
  src/fire_risk.cpp
)
target_include_directories(vigil_maps PUBLIC include)
target_link_libraries(vigil_maps PUBLIC Eigen3::Eigen PkgConfig::GEOGRAPHICLIB PRIVATE OpenMP::OpenMP_CXX)

add_subdirectory(gdal)
