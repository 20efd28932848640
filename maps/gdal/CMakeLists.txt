# vigil_maps_gdal: host-only loading and writing of rasters through GDAL. The firmware never links it.
add_library(vigil_maps_gdal
  src/raster_sampler.cpp
  src/dem_loader.cpp
  src/raster_io.cpp
  src/synthetic_dataset.cpp
  src/fire_risk_layers.cpp
)
target_include_directories(vigil_maps_gdal PUBLIC include PRIVATE src)
target_link_libraries(vigil_maps_gdal PUBLIC vigil_maps PRIVATE GDAL::GDAL OpenMP::OpenMP_CXX)
