# bench: controllers over seeds with common random numbers, sweeps, shards, merging.
add_library(twin_bench bench.cpp bench_output.cpp)
target_link_libraries(twin_bench PUBLIC twin_outputs PRIVATE twin_warnings)
