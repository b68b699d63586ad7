# core: ticks, random streams, the user-error type, field lists, module loading, the
# usable CPUs and the heap on huge pages. The standard library and POSIX only.
add_library(twin_core INTERFACE)
target_include_directories(twin_core INTERFACE ${PROJECT_SOURCE_DIR})
