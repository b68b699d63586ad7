# plant: the Bullet cart-pendulum with its servo drive and the exact LTI plant.
# The only engine library that sees Bullet.
add_library(twin_plant plant.cpp actuator.cpp bullet_plant.cpp linear_plant.cpp pade_exponential.cpp)
# Eigen's exponential and its product with the state in their bits: no product fused
# with a sum (pade_exponential.h, linear_plant.cpp)
set_source_files_properties(pade_exponential.cpp linear_plant.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(twin_plant PUBLIC twin_core twin_control twin_network twin_vision PRIVATE twin_warnings twin_bullet)
# the exponential's steps, built once per x86-64 level, each in a namespace of its own
# (pade_levels.h). The loops the compiler vectorizes stay at 16 bytes: at 32, the held
# rows' steps of Section VI's system took 154 ns against 132 ns (BM_PlantExponential/1/0)
# and the dense ones gained nothing; the products' four rows at once are intrinsics
twin_levels(twin_plant pade_levels.cpp DEFINE TWIN_PADE_LEVEL WIDE_DEFINE TWIN_PADE_WIDE_LEVELS WIDE x86-64-v3
            OPTIONS -mprefer-vector-width=128)
