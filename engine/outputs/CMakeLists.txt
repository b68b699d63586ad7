# outputs: files and reports for people and scripts (CSV, JSON, text, video, overlays).
add_library(twin_outputs atomic_file.cpp output_dir.cpp program.cpp run_files.cpp design_report.cpp network_report.cpp overlay.cpp video_writer.cpp vision_check.cpp)
target_link_libraries(twin_outputs PUBLIC twin_scene PRIVATE twin_warnings)
