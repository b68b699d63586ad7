# scene: the sections of a scene file read strictly from YAML, written as JSON and
# documented, each from its one field list; the rules between sections. Knows the
# loop's configuration (plain data), not its machinery, and no report.
add_library(twin_scene scene_yaml.cpp visitors.cpp scene.cpp scene_design.cpp bench_config.cpp)
target_link_libraries(twin_scene
  PUBLIC twin_loop yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE twin_warnings)
