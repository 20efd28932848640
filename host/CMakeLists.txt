# vigil_host: the host CLI's commands as a library (tested directly); vigil: the thin executable.
add_library(vigil_host
  src/site_file.cpp
  src/toml_reader.cpp
  src/progress_bar.cpp
  src/terrain_generate.cpp
  src/site_setup.cpp
  src/maps_build.cpp
  src/maps_query.cpp
  src/maps_export.cpp
  src/weather_csv.cpp
  src/risk_fwi.cpp
  src/risk_layers_file.cpp
  src/risk_build.cpp
  src/evaluate.cpp
  src/simulate.cpp
  src/sim_suite.cpp
)
target_include_directories(vigil_host PUBLIC include PRIVATE src)
target_link_libraries(vigil_host
  PUBLIC vigil_maps vigil_maps_gdal
  PRIVATE vigil_storage vigil_eval vigil_sim opencv_imgcodecs OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

add_executable(vigil src/main.cpp)
target_link_libraries(vigil PRIVATE vigil_host CLI11::CLI11)
