# The pygamer API reference (docs/api, Sphinx): `cmake --build build --target docs` writes HTML to
# build/docs/api. Registered only when sphinx-build (Debian python3-sphinx) is found, because the
# reference is generated from the docstrings of the built module.
find_program(SPHINX_BUILD_EXECUTABLE sphinx-build)
if(SPHINX_BUILD_EXECUTABLE)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E env "GAMER_PYTHON_DIR=${GAMER_PYTHON_DIR}"
            "${GAMER_PYTHON}" "${SPHINX_BUILD_EXECUTABLE}" -W --keep-going -n -q -b html
            "${CMAKE_CURRENT_SOURCE_DIR}/api" "${CMAKE_CURRENT_BINARY_DIR}/api"
    DEPENDS pygamer_core
    USES_TERMINAL
    COMMENT "pygamer API reference -> ${CMAKE_CURRENT_BINARY_DIR}/api/index.html")
else()
  message(STATUS "sphinx-build not found: no `docs` target (apt-get install python3-sphinx)")
endif()
