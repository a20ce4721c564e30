# One .cpp per area under src/; every file there belongs to the library.
file(GLOB GAMER_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
configure_file(src/version.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/version.cpp" @ONLY)

add_library(gamer_core STATIC ${GAMER_CORE_SOURCES} "${CMAKE_CURRENT_BINARY_DIR}/version.cpp")
add_library(gamer::core ALIAS gamer_core)
target_include_directories(gamer_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(gamer_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX TetGen::tet)
gamer_warnings(gamer_core)
