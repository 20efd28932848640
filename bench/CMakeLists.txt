# Benchmarks: programs that print figures for docs/PERFORMANCE.md (not tests).
add_executable(bench_raycast bench_raycast.cpp)
target_link_libraries(bench_raycast PRIVATE vigil_maps vigil_maps_gdal vigil_storage)
target_compile_definitions(bench_raycast PRIVATE VIGIL_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

add_executable(bench_fire_risk bench_fire_risk.cpp)
target_link_libraries(bench_fire_risk PRIVATE vigil_host vigil_maps vigil_maps_gdal vigil_storage OpenMP::OpenMP_CXX)
target_compile_definitions(bench_fire_risk PRIVATE VIGIL_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

add_executable(bench_detect bench_detect.cpp)
target_link_libraries(bench_detect PRIVATE vigil_detect opencv_imgproc opencv_video)
target_compile_definitions(bench_detect PRIVATE VIGIL_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
