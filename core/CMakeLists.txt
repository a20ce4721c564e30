# One folder per area under src/ (mesh, io, conditioning, repair, analysis, molecules, volumes,
# tetrahedralization, export), as under include/gamer/; every .cpp there belongs to the library.
file(GLOB_RECURSE GAMER_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
configure_file(src/version.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/version.cpp" @ONLY)

add_library(gamer_core STATIC ${GAMER_CORE_SOURCES} "${CMAKE_CURRENT_BINARY_DIR}/version.cpp")
add_library(gamer::core ALIAS gamer_core)
target_include_directories(gamer_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
# The areas' internal headers, as "area/header.h"; kept apart from the public include/gamer.
target_include_directories(gamer_core PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(gamer_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX TetGen::tet)
# HDF5 (libhdf5-dev, C API) for the XDMF+HDF5 exporter.
# The serial build explicitly: with python3-dolfinx installed, libhdf5.so and hdf5.h may point at the
# OpenMPI build. (FindHDF5 needs the C language, which this project does not enable.)
find_path(GAMER_HDF5_INCLUDE_DIR hdf5.h PATHS /usr/include/hdf5/serial NO_DEFAULT_PATH)
find_path(GAMER_HDF5_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial REQUIRED)
find_library(GAMER_HDF5_LIBRARY NAMES hdf5_serial REQUIRED)
target_include_directories(gamer_core PRIVATE "${GAMER_HDF5_INCLUDE_DIR}")
target_link_libraries(gamer_core PRIVATE "${GAMER_HDF5_LIBRARY}")
gamer_warnings(gamer_core)
