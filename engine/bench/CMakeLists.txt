# bench: controllers over seeds with common random numbers, sweeps, shards, merging.
add_library(twin_bench bench.cpp bench_output.cpp)
# the version in report.md is project(VERSION)'s
set_source_files_properties(bench.cpp PROPERTIES COMPILE_DEFINITIONS TWIN_VERSION="${PROJECT_VERSION}")
target_link_libraries(twin_bench PUBLIC twin_outputs PRIVATE twin_warnings)
