# One .cpp per area under src/; every file there belongs to the library.
file(GLOB GAMER_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
configure_file(src/version.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/version.cpp" @ONLY)

add_library(gamer_core STATIC ${GAMER_CORE_SOURCES} "${CMAKE_CURRENT_BINARY_DIR}/version.cpp")
add_library(gamer::core ALIAS gamer_core)
target_include_directories(gamer_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(gamer_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX TetGen::tet)
# HDF5 (libhdf5-dev, C API) for the XDMF+HDF5 exporter.
# (pkg-config: FindHDF5 needs the C language, which this project does not enable.)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GAMER_HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
target_link_libraries(gamer_core PRIVATE PkgConfig::GAMER_HDF5)
gamer_warnings(gamer_core)
