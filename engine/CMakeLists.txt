# engine: scenes, the closed loop and the `twin` command line. Uses control (and,
# as they arrive, network and vision); nothing below it includes engine.
add_library(twin_engine
  scene_yaml.cpp
  scene.cpp
  scene_network.cpp
  design_report.cpp
  atomic_file.cpp
  network_report.cpp
  plant.cpp
  actuator.cpp
  bullet_plant.cpp
  linear_plant.cpp
  closed_loop.cpp
  vision_pipeline.cpp
  overlay.cpp
  video_writer.cpp
  bench.cpp
  bench_output.cpp
)
target_include_directories(twin_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(twin_engine PRIVATE TWIN_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(twin_engine
  PUBLIC twin_control twin_network twin_vision yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE twin_warnings twin_bullet)

add_executable(twin twin_main.cpp)
target_link_libraries(twin PRIVATE twin_engine CLI11::CLI11 twin_warnings)
set_target_properties(twin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
