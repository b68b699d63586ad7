# core: ticks, random streams, the user-error type, field lists, module loading and the
# usable CPUs. The standard library and POSIX only.
add_library(twin_core INTERFACE)
target_include_directories(twin_core INTERFACE ${PROJECT_SOURCE_DIR})
