# Three suites, all run by ctest: C++ GoogleTest, pytest on pygamer, pytest inside headless Blender.
set(GAMER_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The shared test data (shared/data)")
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB GAMER_CPP_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_*.cpp")
add_executable(gamer_tests ${GAMER_CPP_TESTS})
target_include_directories(gamer_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/cpp")
target_link_libraries(gamer_tests PRIVATE gamer::core GTest::gtest GTest::gtest_main)
target_compile_definitions(gamer_tests PRIVATE GAMER_DATA_DIR="${GAMER_DATA_DIR}")
gamer_warnings(gamer_tests)
gtest_discover_tests(gamer_tests TEST_PREFIX "cpp." DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "GAMER_DATA_DIR=${GAMER_DATA_DIR}")

if(GAMER_BUILD_PYTHON)
  set(GAMER_TEST_ENV
    "PYTHONPATH=${GAMER_PYTHON_DIR}"
    "GAMER_DATA_DIR=${GAMER_DATA_DIR}"
    "GAMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "GAMER_BUILD_DIR=${CMAKE_BINARY_DIR}")
  add_test(NAME python
    COMMAND "${GAMER_PYTHON}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/python")
  set_tests_properties(python PROPERTIES ENVIRONMENT "${GAMER_TEST_ENV}" TIMEOUT 1800)

  # The downloads package_addon.py makes from the repaired wheel (the pygamer_wheel fixture
  # writes build/wheel/): their checks, self-containment, Blender's extension validator, and the
  # extension installed into bpy 4.5 from build/venv (.ci/setup).
  add_test(NAME packaging
    COMMAND "${GAMER_PYTHON}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/packaging")
  set_tests_properties(packaging PROPERTIES
    ENVIRONMENT "${GAMER_TEST_ENV};GAMER_VENV_DIR=${CMAKE_BINARY_DIR}/venv"
    FIXTURES_REQUIRED pygamer_wheel TIMEOUT 1800)

  if(BLENDER_EXECUTABLE)
    add_test(NAME blender
      COMMAND "${BLENDER_EXECUTABLE}" -b --factory-startup --python-exit-code 1
              -P "${CMAKE_CURRENT_SOURCE_DIR}/blender/run_tests.py" -- "${CMAKE_CURRENT_SOURCE_DIR}/blender")
    set_tests_properties(blender PROPERTIES ENVIRONMENT "${GAMER_TEST_ENV}" TIMEOUT 1800)
  else()
    message(WARNING "blender not found: the Blender test suite is not registered")
  endif()
endif()
