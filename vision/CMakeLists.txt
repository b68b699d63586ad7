# vision: the renderer, the virtual acA640-120gm camera and the OpenCV estimator. Sees
# the rig's bodies and a rig::Pose (engine/rig), never the physics engine. Three libraries:
# - twin_vision, linked into the twin: OpenCV's core, imgproc and calib3d and libpng;
# - twin_gl, the OSMesa drawing (render/renderer_gl.cpp and gl_bodies.cpp, the only code that
#   includes GL), a
#   module opened on the first render (engine/core/module.h), so that commands which
#   never render do not load OSMesa and LLVM;
# - twin_mesh, OBJ and STL files through Assimp, a module opened on the first mesh.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
find_package(PNG REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)

# one folder by job, each including only the ones above it in this list:
#   pixels     the per-pixel loops per x86-64 level
#   optics     the camera model, the EMVA 1288 sensor, calibration files
#   render     the renderer (its OSMesa module), its copy in a process, meshes, PNG files
#   camera     the virtual camera: sub-frames, image formation, its rig
#   estimate   the OpenCV edge/Hough estimator
#   calibrate  checkerboard calibration as a user does it
add_library(twin_vision
  pixels/pixel_levels.cpp
  optics/camera_model.cpp
  optics/calibration.cpp
  optics/sensor_model.cpp
  render/png_file.cpp
  render/renderer.cpp
  render/render_process.cpp
  render/mesh.cpp
  render/rig_meshes.cpp
  camera/camera_rig.cpp
  camera/camera_sensor.cpp
  camera/camera_image.cpp
  estimate/estimator.cpp
  estimate/hough_near.cpp
  calibrate/checkerboard_calibration.cpp
)
target_include_directories(twin_vision PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(twin_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(twin_vision PUBLIC twin_rig opencv_core opencv_imgproc opencv_calib3d PRIVATE PNG::PNG ${CMAKE_DL_LIBS}
                      twin_warnings)
twin_pch(twin_vision <opencv2/core.hpp> <opencv2/imgproc.hpp>)
# The per-pixel loops (pixels/pixel_loops.h), built once per x86-64 level, each in a namespace
# of its own: products and sums never fused, so that every level gives the same bits,
# and sqrt without errno, so that the square root vectorizes
twin_levels(twin_vision pixels/pixel_loops.cpp DEFINE TWIN_PIXEL_LEVEL WIDE_DEFINE TWIN_PIXEL_WIDE_LEVELS
            WIDE x86-64-v3 x86-64-v4 OPTIONS -fno-math-errno)
# the Hough votes as OpenCV's baseline build computes them: a product and a sum, never fused
set_source_files_properties(estimate/hough_near.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off
                            SKIP_PRECOMPILE_HEADERS ON)

add_library(twin_gl MODULE render/renderer_gl.cpp render/gl_bodies.cpp)
target_include_directories(twin_gl PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(twin_gl SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${OSMESA_INCLUDE_DIR})
target_link_libraries(twin_gl PRIVATE opencv_core ${OSMESA_LIBRARY} twin_warnings)
twin_module(twin_gl)
# OBJ and STL files through Assimp, a module opened on the first mesh (render/mesh.h)
find_package(assimp REQUIRED)
add_library(twin_mesh MODULE render/mesh_assimp.cpp)
target_include_directories(twin_mesh PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(twin_mesh SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(twin_mesh PRIVATE assimp::assimp twin_warnings)
twin_module(twin_mesh)
# whatever renders needs the modules built
add_dependencies(twin_vision twin_gl twin_mesh)
