# outputs: files and reports for people and scripts (CSV, JSON, text, video, overlays).
add_library(twin_outputs atomic_file.cpp output_dir.cpp frames_dir.cpp program.cpp run_files.cpp design_report.cpp network_report.cpp overlay.cpp video_codec.cpp video_writer.cpp vision_check.cpp)
target_link_libraries(twin_outputs PUBLIC twin_scene PRIVATE twin_warnings)

# the FFmpeg video codec, a module opened on the first video (video_codec.h)
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
add_library(twin_video MODULE video_ffmpeg.cpp)
target_include_directories(twin_video PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(twin_video SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(twin_video PRIVATE opencv_core opencv_imgproc opencv_videoio PkgConfig::FFMPEG twin_warnings)
twin_module(twin_video)
add_dependencies(twin_outputs twin_video)
