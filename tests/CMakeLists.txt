include(GoogleTest)

function(twin_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main twin_warnings ${TWIN_TEST_LIBS})
  if(DEFINED TWIN_TEST_PCH)
    twin_pch(${name} <gtest/gtest.h> ${TWIN_TEST_PCH})
  endif()
  target_compile_definitions(${name} PRIVATE TWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

set(TWIN_TEST_LIBS)
twin_test(layers_tests layers_test.cpp)

# the tests read images and videos back with OpenCV's own codecs, which the twin does
# not link (it writes PNG with libpng and video through its module)
find_package(OpenCV REQUIRED COMPONENTS imgcodecs videoio)

set(TWIN_TEST_LIBS twin_control)
set(TWIN_TEST_PCH <Eigen/Dense>)
twin_test(control_tests
  control/discretize_test.cpp
  control/extended_system_test.cpp
  control/pole_placement_test.cpp
  control/riccati_test.cpp
  control/hinf_test.cpp
  control/paper_gains_test.cpp
  control/controller_test.cpp
  control/design_test.cpp
)

set(TWIN_TEST_LIBS twin_engine)
set(TWIN_TEST_PCH ${TWIN_PCH_SCENE})
# one folder per engine layer (engine/LAYER), one binary for them all
twin_test(engine_tests
  engine/rig/rig_bodies_test.cpp
  engine/plant/bullet_plant_test.cpp
  engine/plant/linear_plant_test.cpp
  engine/plant/model_ingredients_test.cpp
  engine/loop/closed_loop_test.cpp
  engine/loop/encoder_test.cpp
  engine/loop/channel_effects_test.cpp
  engine/loop/kalman_test.cpp
  engine/loop/closed_loop_vision_test.cpp
  engine/loop/fault_scenes_test.cpp
  engine/scene/scene_test.cpp
  engine/scene/scene_roundtrip_test.cpp
  engine/scene/scene_fuzz_test.cpp
  engine/scene/asset_fuzz_test.cpp
  engine/scene/reliability_test.cpp
  engine/outputs/samples_csv_test.cpp
  engine/outputs/video_test.cpp
  engine/bench/bench_test.cpp
  engine/bench/bench_scene_test.cpp
  engine/serve/serve_test.cpp
  engine/serve/real_time_thread_test.cpp
  engine/cli/cli_test.cpp
  engine/cli/cli_run_test.cpp
  engine/cli/cli_vision_test.cpp
)
target_include_directories(engine_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/engine)
target_link_libraries(engine_tests PRIVATE twin_bullet opencv_imgcodecs opencv_videoio)
target_compile_definitions(engine_tests PRIVATE TWIN_BINARY="$<TARGET_FILE:twin>")
add_dependencies(engine_tests twin)

set(TWIN_TEST_LIBS twin_network)
unset(TWIN_TEST_PCH)
twin_test(network_tests
  network/delay_model_test.cpp
  network/channel_test.cpp
  network/wire_test.cpp
)

set(TWIN_TEST_LIBS twin_vision)
set(TWIN_TEST_PCH <opencv2/core.hpp> <opencv2/imgproc.hpp>)
twin_test(vision_tests vision/estimator_test.cpp vision/renderer_test.cpp vision/camera_sensor_test.cpp
          vision/sensor_model_test.cpp vision/calibration_test.cpp
          vision/hough_near_test.cpp vision/pixel_loops_test.cpp vision/render_process_test.cpp
          vision/rig_meshes_test.cpp)
# the formulas one pixel at a time, each product and sum rounded alone as in the loops
set_source_files_properties(vision/pixel_loops_test.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off
                            SKIP_PRECOMPILE_HEADERS ON)
target_link_libraries(vision_tests PRIVATE opencv_imgcodecs)

# benchmarks: built with the tests, run by hand (docs/performance.md)
if(TWIN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(twin_benchmarks benchmarks/vision_benchmark.cpp benchmarks/loop_benchmark.cpp)
  target_link_libraries(twin_benchmarks PRIVATE twin_engine benchmark::benchmark twin_warnings twin_bullet)
  target_compile_definitions(twin_benchmarks PRIVATE TWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# the shipped meshes are what their script makes, and the bench that uses them loads
add_test(NAME Assets.MeshesAreWhatTheirScriptMakesAndLoad
         COMMAND bash -c "set -e; d=$(mktemp -d); trap 'rm -rf $d' EXIT
           python3 ${PROJECT_SOURCE_DIR}/scripts/make_meshes.py $d
           for f in cart_belt_clamp.obj power_supply.stl; do cmp $d/$f ${PROJECT_SOURCE_DIR}/assets/meshes/$f; done
           $<TARGET_FILE:twin> validate ${PROJECT_SOURCE_DIR}/scenes/nipvss.yaml --set 'plant.bodies={file: ../assets/rig/nipvss_cluttered.yaml}' > /dev/null")

# the reference in docs/ reads in a terminal: no line over 120 characters
add_test(NAME Docs.NoLineOver120Characters COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_line_length.py ${PROJECT_SOURCE_DIR})

# an installed copy runs from another folder with its scripts and scenes
add_test(NAME Install.RelocatableCopyRunsFromAnotherFolder
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} $<IF:$<BOOL:${TWIN_BUILD_PYTHON}>,python,>)

# a full disk leaves nothing in --out and names ENOSPC
add_test(NAME Outputs.AFullDiskLeavesNothingAndSaysWhy
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/full_disk_test.sh $<TARGET_FILE:twin> ${PROJECT_SOURCE_DIR}/scenes)

# SIGINT/SIGTERM leave nothing behind; --force after SIGKILL equals a clean run
add_test(NAME Interrupt.SignalsLeaveNoPartialFiles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:twin> ${PROJECT_SOURCE_DIR}/scenes)

# twin serve and twin control on loopback: lockstep equals twin run, a killed peer, refusals
add_test(NAME Serve.LockstepCommandLineOnLoopback
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/serve_cli_test.sh $<TARGET_FILE:twin> ${PROJECT_SOURCE_DIR}/scenes)

# shards from two copies of the project at different paths merge anywhere; bad sets refused
add_test(NAME Bench.ShardsFromTwoCopiesMergeAnywhere
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shards_test.sh $<TARGET_FILE:twin> ${PROJECT_SOURCE_DIR})

# scripts/slurm on a one-node cluster of this machine's own daemons: equal to one run,
# a failed shard named and retried
add_test(NAME Slurm.SubmitMergeAndRetryOnOneNode
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:twin> ${PROJECT_SOURCE_DIR})

# a test-only controller, delay model, plant and sensing source added to a copy of the
# project by the steps of docs/architecture.md, built and run; incomplete kinds refused
if(TWIN_EXTENSION_TEST)
  add_test(NAME Extension.AKindOfEachAddedByTheDocumentedSteps
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/extension_test.sh ${PROJECT_SOURCE_DIR})
  # the longest test (a build of the copy): scheduled first, beside the others
  set_tests_properties(Extension.AKindOfEachAddedByTheDocumentedSteps PROPERTIES TIMEOUT 900 COST 10000)
endif()

# the Python module (tests/python): one test per file, so that CTest runs them side by
# side; pytest's exit code 5 (no test collected) fails as any other
if(TWIN_BUILD_PYTHON)
  file(GLOB TWIN_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test ${TWIN_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME Python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
    set_tests_properties(Python.${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TWIN_CLI=$<TARGET_FILE:twin>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
