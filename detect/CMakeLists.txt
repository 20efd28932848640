# vigil_detect: the detector interface (and, with issue #5, the three methods and adaptations).
# Pure: OpenCV core/imgproc only.
add_library(vigil_detect src/detector.cpp)
target_include_directories(vigil_detect PUBLIC include)
target_link_libraries(vigil_detect PUBLIC opencv_core PRIVATE opencv_imgproc)
