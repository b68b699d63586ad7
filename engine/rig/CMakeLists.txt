# rig: the physical lab bench as data (its bodies, read from assets/rig/*.yaml, and the
# moving bodies' pose). Below the plant and vision alike: the Bullet builder takes its
# masses, the renderer its shapes and reflectances, the estimator its sizes.
add_library(twin_rig INTERFACE)
target_link_libraries(twin_rig INTERFACE twin_core)
