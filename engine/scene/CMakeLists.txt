# scene: plain configuration data, read strictly from YAML and written as JSON.
# Knows no loop and no report.
add_library(twin_scene scene_yaml.cpp scene.cpp scene_network.cpp)
target_link_libraries(twin_scene
  PUBLIC twin_core twin_control twin_network twin_vision yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE twin_warnings)
