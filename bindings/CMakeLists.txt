# The extension module pygamer._core: module.cpp calls one bind_<area>() per core area.
file(GLOB GAMER_BIND_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bind_*.cpp")
pybind11_add_module(pygamer_core MODULE module.cpp ${GAMER_BIND_SOURCES})
target_link_libraries(pygamer_core PRIVATE gamer::core)
gamer_warnings(pygamer_core)

set(GAMER_PYTHON_DIR "${CMAKE_BINARY_DIR}/python" CACHE INTERNAL "Where the importable pygamer package is built")
set_target_properties(pygamer_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${GAMER_PYTHON_DIR}/pygamer"
  # Shared libraries we bundle in the add-on zip sit next to the module.
  BUILD_RPATH "$ORIGIN"
  INSTALL_RPATH "$ORIGIN")

# The pure-Python part of the package is copied beside the extension on every build.
file(GLOB GAMER_PY_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/pygamer/*.py")
add_custom_target(pygamer_python ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory "${GAMER_PYTHON_DIR}/pygamer"
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${GAMER_PY_SOURCES} "${GAMER_PYTHON_DIR}/pygamer/"
  DEPENDS ${GAMER_PY_SOURCES}
  COMMENT "Copying pygamer Python sources")
add_dependencies(pygamer_core pygamer_python)

# The wheel (scikit-build-core sets SKBUILD): the package is installed into the wheel's platlib as
# pygamer/ (the .py files and _core). Other builds install nothing; they use GAMER_PYTHON_DIR.
if(SKBUILD)
  install(FILES ${GAMER_PY_SOURCES} DESTINATION pygamer)
  install(TARGETS pygamer_core LIBRARY DESTINATION pygamer)
endif()
