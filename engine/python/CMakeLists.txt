# python: `import twin`, the engine's libraries bound with pybind11 (the extension
# twin._twin) and the package around it (twin/*.py: the environment, the spaces, the
# bench over an executor). In the build tree the package is build/python/twin
# (PYTHONPATH=build/python); `cmake --install` puts it into the prefix's
# lib/python3/dist-packages.
#
# The Python it is built for is Debian's /usr/bin/python3, whose numpy, pytest and
# dask scripts/install-deps.sh installs, unless -DPython3_EXECUTABLE names another.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the twin module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(TWIN_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/twin)
# NO_EXTRAS: no link-time optimization (the engine it binds is built as for the command line)
pybind11_add_module(twin_python NO_EXTRAS module.cpp scene_bindings.cpp run_bindings.cpp python_law.cpp env_bindings.cpp estimator_bindings.cpp
                    bench_bindings.cpp)
target_include_directories(twin_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(twin_python PRIVATE twin_bench twin_warnings)
# pybind11 (Python.h) first, as it asks
twin_pch(twin_python <pybind11/pybind11.h> <pybind11/numpy.h> ${TWIN_PCH_SCENE})
target_compile_definitions(twin_python PRIVATE TWIN_VERSION="${PROJECT_VERSION}")
set_target_properties(twin_python PROPERTIES OUTPUT_NAME _twin LIBRARY_OUTPUT_DIRECTORY ${TWIN_PYTHON_DIR})

file(GLOB TWIN_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/twin/*.py)
foreach(source ${TWIN_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${TWIN_PYTHON_DIR}/${name} COPYONLY)
endforeach()

set(TWIN_PYTHON_INSTALL_DIR lib/python3/dist-packages/twin CACHE STRING "Where cmake --install puts the package")
install(TARGETS twin_python LIBRARY DESTINATION ${TWIN_PYTHON_INSTALL_DIR})
install(FILES ${TWIN_PYTHON_SOURCES} DESTINATION ${TWIN_PYTHON_INSTALL_DIR})
