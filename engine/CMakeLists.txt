# engine: the layers of the twin, each its own library, includes only downward
# (tests/layers_test.cpp checks it):
#   core -> plant -> loop -> scene -> outputs -> bench -> cli (the `twin` executable)
# with serve (the UDP plant and peer) on loop, beside scene, under cli
# core sits below control, network and vision too.
add_subdirectory(plant)
add_subdirectory(loop)
add_subdirectory(scene)
add_subdirectory(outputs)
add_subdirectory(bench)
add_subdirectory(serve)
add_subdirectory(cli)

# everything the engine offers, for the tests and benchmarks
add_library(twin_engine INTERFACE)
target_link_libraries(twin_engine INTERFACE twin_bench twin_serve)
