# core: ticks, random streams and the user-error type. Standard library only.
add_library(twin_core INTERFACE)
target_include_directories(twin_core INTERFACE ${PROJECT_SOURCE_DIR})
