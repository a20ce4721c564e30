cmake_minimum_required(VERSION 3.25)
# The release version lives in cmake/GamerVersion.cmake (GAMER_RELEASE_VERSION); git describe refines it.
include(cmake/GamerVersion.cmake)
project(gamer VERSION ${GAMER_RELEASE_VERSION} LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GAMER_BUILD_PYTHON "Build the pygamer Python module" ON)
option(GAMER_BUILD_TESTS "Build the test suites" ON)
option(GAMER_BUILD_BENCHMARKS "Build the benchmark programs" ON)

# Blender on Debian 12 runs the system interpreter; build for exactly that one, not a pyenv shim.
set(GAMER_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter the module is built for")

gamer_detect_version(GAMER_VERSION_STRING)
message(STATUS "GAMer version ${GAMER_VERSION_STRING}")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
include(cmake/FindTetGen.cmake)

# Warnings apply to our own targets only (set per target in gamer_warnings()).
function(gamer_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()

find_program(BLENDER_EXECUTABLE blender)  # the Blender test suite and the demo need it

add_subdirectory(core)
if(GAMER_BUILD_PYTHON)
  # A wheel build (scikit-build-core sets SKBUILD) is for the interpreter that runs the backend,
  # which passes it as Python_EXECUTABLE; every other build is for GAMER_PYTHON.
  if(NOT SKBUILD)
    set(Python_EXECUTABLE "${GAMER_PYTHON}")
  endif()
  find_package(Python 3.11 EXACT REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(bindings)
  if(NOT SKBUILD)
    include(cmake/GamerWheel.cmake)   # the `wheel` target: build/wheel/pygamer-*-manylinux_*.whl
  endif()
endif()
if(GAMER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GAMER_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(GAMER_BUILD_PYTHON AND NOT SKBUILD)
  add_subdirectory(docs)   # the `docs` target: the pygamer API reference (Sphinx)
endif()

# The README's main job: the seed's protein workflow (Fig. 4) as a headless Blender batch that drives
# the add-on's operators, on the bundled 2JHO structure (blendgamer/workflow_protein.py,
# docs/workflow-protein.md). A 1 A grid keeps the surface faithful; 3 A box triangles keep the far
# field, and so the run (about a minute on 2 cores), small.
if(GAMER_BUILD_PYTHON AND BLENDER_EXECUTABLE AND NOT SKBUILD)
  add_custom_target(demo
    COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${GAMER_PYTHON_DIR}"
            "${BLENDER_EXECUTABLE}" -b --factory-startup --python-exit-code 1
            -P "${PROJECT_SOURCE_DIR}/blendgamer/batch.py" --
            protein-workflow "${PROJECT_SOURCE_DIR}/docs/examples/data/2jho.pdb"
            --spacing 1.0 --box-edge-length 3.0 --output "${CMAKE_BINARY_DIR}/protein-output"
    DEPENDS pygamer_core pygamer_python
    USES_TERMINAL
    COMMENT "Main job: the protein workflow on docs/examples/data/2jho.pdb in headless Blender")
endif()
