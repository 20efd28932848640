# vigil_eval: dataset format, the paper's measures, the runner, reports and plots (gnuplot).
add_library(vigil_eval src/measures.cpp src/dataset.cpp src/runner.cpp src/report.cpp
  src/scene_maps.cpp)
target_include_directories(vigil_eval PUBLIC include)
target_link_libraries(vigil_eval
  PUBLIC vigil_detect
  PRIVATE vigil_storage opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
