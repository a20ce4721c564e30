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

  if(BLENDER_EXECUTABLE)
    add_test(NAME blender
      COMMAND "${BLENDER_EXECUTABLE}" -b --factory-startup --python-exit-code 1
              -P "${CMAKE_CURRENT_SOURCE_DIR}/blender/run_tests.py" -- "${CMAKE_CURRENT_SOURCE_DIR}/blender")
    set_tests_properties(blender PROPERTIES ENVIRONMENT "${GAMER_TEST_ENV}" TIMEOUT 1800)
  else()
    message(WARNING "blender not found: the Blender test suite is not registered")
  endif()

  # The pygamer wheel (cmake/GamerWheel.cmake). wheel.build makes it once, as the fixture
  # pygamer_wheel; every test that uses build/wheel/pygamer-*.whl declares
  # FIXTURES_REQUIRED pygamer_wheel. It compiles the core again, so it takes both cores.
  set(GAMER_WHEEL_TEST_ENV
    "GAMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "GAMER_WHEEL_DIR=${GAMER_WHEEL_DIR}"
    "GAMER_WHEEL_PLAT=${GAMER_WHEEL_PLAT}")
  add_test(NAME wheel.build COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}" --target wheel)
  set_tests_properties(wheel.build PROPERTIES FIXTURES_SETUP pygamer_wheel PROCESSORS 2 TIMEOUT 3600)
  # auditwheel's verdict on the repaired wheel (and that the check fails where it must).
  add_test(NAME wheel.policy
    COMMAND "${GAMER_TOOLS_PYTHON}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/wheel/test_wheel_policy.py")
  set_tests_properties(wheel.policy PROPERTIES FIXTURES_REQUIRED pygamer_wheel
    ENVIRONMENT "${GAMER_WHEEL_TEST_ENV}" TIMEOUT 600)
  # tests/python against the wheel installed in a fresh venv that sees neither the build tree nor
  # the -dev packages' libraries.
  add_test(NAME wheel.venv
    COMMAND "${GAMER_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/wheel/run_suite_in_venv.py"
            --wheel-dir "${GAMER_WHEEL_DIR}" --plat "${GAMER_WHEEL_PLAT}")
  set_tests_properties(wheel.venv PROPERTIES FIXTURES_REQUIRED pygamer_wheel
    ENVIRONMENT "GAMER_DATA_DIR=${GAMER_DATA_DIR};GAMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 1800)
  # The installed wheel smooths, tetrahedralizes and writes HDF5 where Debian's libtet, HDF5 and
  # libgomp cannot be loaded (a private mount namespace hides them; skipped where none is allowed).
  add_test(NAME wheel.no_system_libs
    COMMAND "${GAMER_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/wheel/run_without_system_libs.py"
            --wheel-dir "${GAMER_WHEEL_DIR}" --plat "${GAMER_WHEEL_PLAT}")
  set_tests_properties(wheel.no_system_libs PROPERTIES FIXTURES_REQUIRED pygamer_wheel
    SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
