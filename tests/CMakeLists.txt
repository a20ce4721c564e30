# Three suites, all run by ctest: C++ GoogleTest, pytest on pygamer, pytest inside headless Blender.
set(GAMER_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "The shared test data (shared/data)")
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB GAMER_CPP_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_*.cpp")
# fuzz/checked_readers.cpp: the reader contract the fuzzers check, for the replay of their findings
# (test_fuzz_regressions.cpp).
add_executable(gamer_tests ${GAMER_CPP_TESTS} "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/checked_readers.cpp")
# core/src: a few tests reach an area's internal header (conditioning/coarsen_guard.h).
target_include_directories(gamer_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/cpp" "${CMAKE_CURRENT_SOURCE_DIR}/fuzz"
                           "${PROJECT_SOURCE_DIR}/core/src")
target_link_libraries(gamer_tests PRIVATE gamer::core GTest::gtest GTest::gtest_main)
target_compile_definitions(gamer_tests PRIVATE GAMER_DATA_DIR="${GAMER_DATA_DIR}"
                           GAMER_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions")
gamer_warnings(gamer_tests)
gtest_discover_tests(gamer_tests TEST_PREFIX "cpp." DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "GAMER_DATA_DIR=${GAMER_DATA_DIR}")

# tsan_kernels: the tests that run the OpenMP kernels with 1 and 2 threads, alone, for the
# ThreadSanitizer build of tests/tsan/run.sh (clang-14 with LLVM's libomp; off by default).
option(GAMER_TSAN_KERNELS "Build tsan_kernels, the OpenMP kernels' thread tests" OFF)
if(GAMER_TSAN_KERNELS)
  set(kernels smooth normal_smooth edge_flip coarsen_guard curvature quality intersections bvh contour
              molecule_surface)
  list(TRANSFORM kernels PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_")
  list(TRANSFORM kernels APPEND ".cpp")
  add_executable(tsan_kernels ${kernels})
  target_include_directories(tsan_kernels PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/cpp" "${PROJECT_SOURCE_DIR}/core/src")
  target_link_libraries(tsan_kernels PRIVATE gamer::core GTest::gtest GTest::gtest_main)
  target_compile_definitions(tsan_kernels PRIVATE GAMER_DATA_DIR="${GAMER_DATA_DIR}")
endif()

# A short fixed-seed run of the libFuzzer harnesses under ASan and UBSan over every reader
# (tests/fuzz/ci.sh builds them with clang-14; skipped when it is missing). The build takes both cores.
add_test(NAME fuzz.readers COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/ci.sh" "${CMAKE_BINARY_DIR}/fuzz-ci")
set_tests_properties(fuzz.readers PROPERTIES ENVIRONMENT "GAMER_DATA_DIR=${GAMER_DATA_DIR}"
                     SKIP_RETURN_CODE 77 PROCESSORS 2 TIMEOUT 600)

if(GAMER_BUILD_PYTHON)
  # The virtual environments .ci/setup makes from .ci/requirements.txt (bpy-X.Y: Blender as a module).
  set(GAMER_VENV_DIR "${CMAKE_BINARY_DIR}/venv" CACHE PATH "The virtual environments of .ci/requirements.txt")
  set(GAMER_RECORDS_DIR "${CMAKE_BINARY_DIR}/test-records")
  set(GAMER_TEST_ENV
    "PYTHONPATH=${GAMER_PYTHON_DIR}:${CMAKE_CURRENT_SOURCE_DIR}"
    "GAMER_DATA_DIR=${GAMER_DATA_DIR}"
    "GAMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "GAMER_BUILD_DIR=${CMAKE_BINARY_DIR}"
    "GAMER_RECORDS_DIR=${GAMER_RECORDS_DIR}")
  # Each suite writes a record (tests/run_record.py) that the checks at the end read.
  set(GAMER_PYTEST -m pytest -q -p no:cacheprovider -p run_record)

  # The downloads package_addon.py makes from the repaired wheel (the pygamer_wheel fixture
  # writes build/wheel/): their checks, self-containment, Blender's extension validator, and the
  # extension installed into bpy 4.5 from build/venv (.ci/setup).
  add_test(NAME packaging
    COMMAND "${GAMER_PYTHON}" ${GAMER_PYTEST} "${CMAKE_CURRENT_SOURCE_DIR}/packaging")
  set_tests_properties(packaging PROPERTIES
    ENVIRONMENT "${GAMER_TEST_ENV};GAMER_VENV_DIR=${GAMER_VENV_DIR};GAMER_SUITE=packaging"
    FIXTURES_REQUIRED "pygamer_wheel;test_records" TIMEOUT 1800)

  add_test(NAME python COMMAND "${GAMER_PYTHON}" ${GAMER_PYTEST} "${CMAKE_CURRENT_SOURCE_DIR}/python")
  set_tests_properties(python PROPERTIES ENVIRONMENT "${GAMER_TEST_ENV};GAMER_SUITE=python"
                       TIMEOUT 1800 FIXTURES_REQUIRED test_records)

  # The Blender suite in every Blender there is: Debian's executable, and the bpy module of each
  # bpy-X.Y virtual environment. With the module, the batch jobs of tests/python (marked
  # `blender`) run again, in that Blender (tests/python/blender_under_test.py).
  set(blenders)
  if(BLENDER_EXECUTABLE)
    list(APPEND blenders "debian=${BLENDER_EXECUTABLE}")
  else()
    message(WARNING "blender not found: the Debian Blender suite is not registered")
  endif()
  file(GLOB bpy_venvs LIST_DIRECTORIES true "${GAMER_VENV_DIR}/bpy-*")
  foreach(venv IN LISTS bpy_venvs)
    get_filename_component(tag "${venv}" NAME)
    list(APPEND blenders "${tag}=${venv}/bin/python")
  endforeach()
  if(NOT bpy_venvs)
    message(WARNING "no bpy virtual environment in ${GAMER_VENV_DIR} (run .ci/setup): "
                    "the Blender suite runs in Debian's Blender only")
  endif()
  set(run_tests "${CMAKE_CURRENT_SOURCE_DIR}/blender/run_tests.py")
  foreach(entry IN LISTS blenders)
    string(REPLACE "=" ";" entry "${entry}")
    list(GET entry 0 tag)
    list(GET entry 1 exe)
    if(tag STREQUAL "debian")
      set(command "${exe}" -b --factory-startup --python-exit-code 1 -P "${run_tests}" --)
    else()
      set(command "${exe}" "${run_tests}")
      add_test(NAME batch.${tag} COMMAND "${GAMER_PYTHON}" ${GAMER_PYTEST} -m blender
                                         "${CMAKE_CURRENT_SOURCE_DIR}/python")
      set_tests_properties(batch.${tag} PROPERTIES
        ENVIRONMENT "${GAMER_TEST_ENV};GAMER_SUITE=batch.${tag};GAMER_BLENDER=${exe}"
        TIMEOUT 1800 FIXTURES_REQUIRED test_records)
    endif()
    add_test(NAME blender.${tag} COMMAND ${command} -p run_record "${CMAKE_CURRENT_SOURCE_DIR}/blender")
    set_tests_properties(blender.${tag} PROPERTIES ENVIRONMENT "${GAMER_TEST_ENV};GAMER_SUITE=blender.${tag}"
                         TIMEOUT 1800 FIXTURES_REQUIRED test_records)
  endforeach()

  # Before the suites: forget the records of an earlier run. After them (FIXTURES_CLEANUP runs
  # once every suite is done): every module they imported comes from a package .ci/ installs.
  add_test(NAME records.reset COMMAND "${CMAKE_COMMAND}" -E rm -rf "${GAMER_RECORDS_DIR}")
  set_tests_properties(records.reset PROPERTIES FIXTURES_SETUP test_records)
  add_test(NAME records.imports COMMAND "${GAMER_PYTHON}" "${PROJECT_SOURCE_DIR}/.ci/check_imports.py"
                                        --venvs "${GAMER_VENV_DIR}" --records "${GAMER_RECORDS_DIR}")
  set_tests_properties(records.imports PROPERTIES FIXTURES_CLEANUP test_records)
  # ... and the table of tested Blenders in docs/blender-addon.md says what this run found
  # (`cmake --build build --target tested-blenders` rewrites it from the last run's records).
  set(tested_blenders "${GAMER_PYTHON}" "${PROJECT_SOURCE_DIR}/docs/tools/tested_blenders.py"
                      "${GAMER_RECORDS_DIR}" "${PROJECT_SOURCE_DIR}/docs/blender-addon.md")
  add_test(NAME records.tested_blenders COMMAND ${tested_blenders})
  set_tests_properties(records.tested_blenders PROPERTIES FIXTURES_CLEANUP test_records)
  add_custom_target(tested-blenders COMMAND ${tested_blenders} --write
                    COMMENT "docs/blender-addon.md: the tested-Blenders table from ${GAMER_RECORDS_DIR}")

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
