# plant: the Bullet cart-pendulum with its servo drive and the exact LTI plant.
# The only engine library that sees Bullet.
add_library(twin_plant plant.cpp actuator.cpp bullet_plant.cpp linear_plant.cpp pade_exponential.cpp)
# Eigen's exponential and its product with the state in their bits: no product fused
# with a sum (pade_exponential.h, linear_plant.cpp)
set_source_files_properties(pade_exponential.cpp linear_plant.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(twin_plant PUBLIC twin_core twin_control twin_network twin_vision PRIVATE twin_warnings twin_bullet)
# the exponential's steps, built once per x86-64 level, each in a namespace of its own
# (pade_levels.h; GCC 12 names the levels in __builtin_cpu_supports)
set(twin_pade_levels baseline)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  list(APPEND twin_pade_levels x86-64-v3)
  set_property(SOURCE pade_exponential.cpp APPEND PROPERTY COMPILE_DEFINITIONS TWIN_PADE_WIDE_LEVELS)
endif()
foreach(level ${twin_pade_levels})
  string(REPLACE "-" "_" name ${level})
  add_library(twin_pade_${name} OBJECT pade_levels.cpp)
  target_include_directories(twin_pade_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(twin_pade_${name} PRIVATE TWIN_PADE_LEVEL=${name})
  target_compile_options(twin_pade_${name} PRIVATE -ffp-contract=off)
  if(NOT level STREQUAL "baseline")
    target_compile_options(twin_pade_${name} PRIVATE -march=${level})
  endif()
  set_target_properties(twin_pade_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(twin_pade_${name} PRIVATE twin_warnings)
  target_sources(twin_plant PRIVATE $<TARGET_OBJECTS:twin_pade_${name}>)
endforeach()
