# bench: controllers over seeds with common random numbers, sweeps, shards, merging.
add_library(twin_bench bench.cpp bench_output.cpp)
target_compile_definitions(twin_bench PRIVATE TWIN_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(twin_bench PUBLIC twin_outputs PRIVATE twin_warnings)
