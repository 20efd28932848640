# Benchmarks: programs that print figures for docs/PERFORMANCE.md (not tests).
add_executable(bench_raycast bench_raycast.cpp)
target_link_libraries(bench_raycast PRIVATE vigil_maps vigil_maps_gdal vigil_storage)
target_compile_definitions(bench_raycast PRIVATE VIGIL_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
