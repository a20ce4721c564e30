# The `wheel` target: the one way the tests and the add-on packager get the pygamer wheel.
#   cmake --build build --target wheel
# builds it with scikit-build-core (pyproject.toml) in the tools venv that .ci/setup makes, then
# repairs it with auditwheel, which copies every library outside the manylinux policy (libtet,
# HDF5 and what it loads, libgomp) into pygamer.libs/. Result: exactly one
# ${GAMER_WHEEL_DIR}/pygamer-<version>-cp311-cp311-<GAMER_WHEEL_PLAT>.whl.
# Not part of ALL: it compiles the core a second time (in build/wheel/cmake, incrementally).
set(GAMER_TOOLS_PYTHON "${CMAKE_BINARY_DIR}/venv/tools/bin/python" CACHE FILEPATH
    "Interpreter of the tools venv (.ci/setup): scikit-build-core, auditwheel, patchelf")
# Debian 12 (glibc 2.36, GCC 12) is the build machine, and its libgomp, HDF5, libcurl, OpenSSL...
# need GLIBC_2.34, and _core GLIBCXX_3.4.29: manylinux_2_34 is the oldest tag those binaries
# meet (auditwheel refuses manylinux_2_28). An older tag needs an older build machine.
set(GAMER_WHEEL_PLAT "manylinux_2_34_x86_64" CACHE STRING
    "auditwheel platform the repaired pygamer wheel is made for")
set(GAMER_WHEEL_DIR "${CMAKE_BINARY_DIR}/wheel" CACHE INTERNAL "Where the repaired pygamer wheel is written")

if(EXISTS "${GAMER_TOOLS_PYTHON}")
  set(GAMER_WHEEL_COMMAND "${GAMER_TOOLS_PYTHON}" "${PROJECT_SOURCE_DIR}/tools/build_wheel.py"
      --source "${PROJECT_SOURCE_DIR}" --output "${GAMER_WHEEL_DIR}"
      --plat "${GAMER_WHEEL_PLAT}" --python "${GAMER_PYTHON}")
else()
  # Configured before .ci/setup made the venv: the target says what to do instead of a bare
  # "No such file or directory".
  set(GAMER_WHEEL_COMMAND "${CMAKE_COMMAND}" -E echo
      "error: ${GAMER_TOOLS_PYTHON} does not exist: run .ci/setup, then configure again"
      COMMAND "${CMAKE_COMMAND}" -E false)
endif()
add_custom_target(wheel
  COMMAND ${GAMER_WHEEL_COMMAND}
  USES_TERMINAL
  COMMENT "pygamer wheel -> ${GAMER_WHEEL_DIR}/pygamer-*-${GAMER_WHEEL_PLAT}.whl")
