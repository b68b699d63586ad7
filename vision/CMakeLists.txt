# vision: the OSMesa renderer, the virtual acA640-120gm camera and the OpenCV
# estimator. Sees a BenchPose, never the physics engine; only renderer.cpp includes GL.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs videoio)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

add_library(twin_vision
  camera_model.cpp
  calibration.cpp
  checkerboard_calibration.cpp
  renderer.cpp
  sensor_model.cpp
  camera_sensor.cpp
  estimator.cpp
)
target_include_directories(twin_vision PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(twin_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_include_directories(twin_vision SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
target_link_libraries(twin_vision PUBLIC ${OpenCV_LIBS} PRIVATE ${OSMESA_LIBRARY} twin_warnings)
# the per-pixel sensor loop vectorizes only when sqrt need not set errno
set_source_files_properties(camera_sensor.cpp sensor_model.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
