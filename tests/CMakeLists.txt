# Catch2 v2 through ctest. The Catch main is compiled once into its own library.
add_library(vigil_catch_main STATIC support/catch_main.cpp support/test_support.cpp)
target_link_libraries(vigil_catch_main PUBLIC Catch2::Catch2)
set(VIGIL_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "the shared real data (DEM, FWI tables)")
target_compile_definitions(vigil_catch_main PRIVATE VIGIL_SHARED_DATA_DIR="${VIGIL_SHARED_DATA_DIR}")

function(vigil_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE support)
  target_link_libraries(${name} PRIVATE vigil_catch_main)
  target_compile_definitions(${name} PRIVATE VIGIL_BINARY="$<TARGET_FILE:vigil>")
  # A test that cannot run here (data absent) says "SKIPPED:" and is reported as skipped.
  # --warn NoTests: a name that matches no test case fails instead of passing empty (CMake splits
  # a test name at ";", and the halves match nothing).
  catch_discover_tests(${name} EXTRA_ARGS --warn NoTests
                       PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
endfunction()

vigil_test(test_maps
  maps/test_camera.cpp
  maps/test_virtual_camera.cpp
  maps/test_raycast_analytic.cpp
  maps/test_geodesy.cpp
  maps/test_fwi.cpp
  maps/test_fire_risk.cpp)
target_link_libraries(test_maps PRIVATE vigil_maps opencv_core opencv_calib3d)

vigil_test(test_maps_gdal
  maps/test_dem_loader.cpp
  maps/test_raycast_real_dem.cpp
  maps/test_fire_risk_layers.cpp
  support/gdal_fixtures.cpp)
target_link_libraries(test_maps_gdal PRIVATE vigil_maps vigil_maps_gdal GDAL::GDAL)

vigil_test(test_storage
  storage/test_layer_codec.cpp
  storage/test_map_store.cpp)
target_link_libraries(test_storage PRIVATE vigil_storage)

vigil_test(test_host
  host/test_site_file.cpp
  host/test_cli.cpp
  host/test_weather_csv.cpp
  host/test_risk_layers_file.cpp
  support/gdal_fixtures.cpp)
target_link_libraries(test_host PRIVATE vigil_host GDAL::GDAL nlohmann_json::nlohmann_json)
add_dependencies(test_host vigil)

vigil_test(test_eval
  eval/test_measures.cpp
  eval/test_dataset_runner.cpp)
target_link_libraries(test_eval PRIVATE vigil_eval opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
add_dependencies(test_eval vigil)

vigil_test(test_sim sim/test_scene.cpp sim/test_suite_cli.cpp)
target_link_libraries(test_sim PRIVATE vigil_sim opencv_imgproc nlohmann_json::nlohmann_json)
target_compile_definitions(test_sim PRIVATE VIGIL_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(test_sim vigil)

vigil_test(test_detect detect/test_adaptation.cpp detect/test_methods.cpp detect/test_placement.cpp
           detect/test_tracker.cpp detect/test_stabiliser.cpp)
target_include_directories(test_detect PRIVATE detect)
target_link_libraries(test_detect PRIVATE vigil_detect opencv_imgproc)
