# vigil_sim: synthetic mast scenes with ground truth, rendered from a preset's maps and the DEM.
add_library(vigil_sim src/scene.cpp)
target_include_directories(vigil_sim PUBLIC include)
target_link_libraries(vigil_sim PUBLIC vigil_maps opencv_core PRIVATE opencv_imgproc OpenMP::OpenMP_CXX)
