# Benchmarks measure the issue targets; run them by hand (see docs/benchmarks.md), not in ctest.
file(GLOB GAMER_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src ${GAMER_BENCH_SOURCES})
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE gamer::core)
  # Shared with the tests: the conditioning recipe of the pipeline tables (tests/cpp/cell_pipeline.h),
  # and, as the tests do, the core's internal headers (bench_tetrahedralize fills tetgenio with the
  # core's fill_tetgenio).
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests/cpp" "${PROJECT_SOURCE_DIR}/core/src")
  gamer_warnings(${name})
endforeach()
