# cli: the `twin` command line, one file per subcommand.
add_executable(twin main.cpp common.cpp cmd_validate.cpp cmd_design.cpp cmd_network.cpp cmd_run.cpp cmd_frame.cpp cmd_bench.cpp cmd_merge.cpp cmd_keys.cpp cmd_calibrate.cpp cmd_vision_check.cpp cmd_serve.cpp)
# the version is project(VERSION)'s
target_compile_definitions(twin PRIVATE TWIN_VERSION="${PROJECT_VERSION}")
target_link_libraries(twin PRIVATE twin_bench twin_serve CLI11::CLI11 twin_warnings)
twin_unity(twin 7)
set_target_properties(twin PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
