# vigil_detect: the detector interface, the paper's three methods and the §5 adaptations.
# Pure: OpenCV core/imgproc only; no files, clocks or sockets.
add_library(vigil_detect
  src/detector.cpp
  src/params.cpp
  src/adaptation.cpp
  src/placement.cpp
  src/image_ops.cpp
  src/stabiliser.cpp
  src/background.cpp
  src/tracker.cpp
  src/method_base.cpp
  src/method1.cpp
  src/method2.cpp
  src/method3.cpp
  src/methods.cpp)
target_include_directories(vigil_detect PUBLIC include)
target_link_libraries(vigil_detect PUBLIC opencv_core PRIVATE opencv_imgproc)
# Nothing here reads floating-point exception flags, so the compiler may evaluate both sides of a
# select: per-pixel loops with conditions (Method 2's bins) then vectorise. Results are unchanged:
# unlike -ffast-math this permits no reassociation and keeps NaN and infinity semantics.
target_compile_options(vigil_detect PRIVATE -fno-trapping-math)
