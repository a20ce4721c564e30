# The pygamer API reference (docs/api, Sphinx): `cmake --build build --target docs` writes HTML to
# build/docs/api. Registered only when sphinx-build (Debian python3-sphinx) is found, because the
# reference is generated from the docstrings of the built module (-E: read them afresh every time,
# since a changed docstring does not change the .rst sources Sphinx tracks).
find_program(SPHINX_BUILD_EXECUTABLE sphinx-build)
if(SPHINX_BUILD_EXECUTABLE)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E env "GAMER_PYTHON_DIR=${GAMER_PYTHON_DIR}"
            "${GAMER_PYTHON}" "${SPHINX_BUILD_EXECUTABLE}" -E -W --keep-going -n -q -b html
            "${CMAKE_CURRENT_SOURCE_DIR}/api" "${CMAKE_CURRENT_BINARY_DIR}/api"
    USES_TERMINAL
    COMMENT "pygamer API reference -> ${CMAKE_CURRENT_BINARY_DIR}/api/index.html")
  add_dependencies(docs pygamer_core)   # which depends on pygamer_python, the .py sources
else()
  message(STATUS "sphinx-build not found: no `docs` target (apt-get install python3-sphinx)")
endif()
