# Standalone benchmark for issue 29: gridsph's own inside test and near-surface distances
# (src/geometry) against CGAL and OpenVDB on the same procedural meshes and lattices. Not part of
# the main build or CI (it needs libcgal-dev, libopenvdb-dev and libtbb-dev, which gridsph does
# not); see README.md for the commands and the results.
cmake_minimum_required(VERSION 3.20)
project(gridsph_sdf_compare LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O2 for every method alike (CMake's Release default is -O3).
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

find_package(OpenMP REQUIRED)
find_package(CGAL REQUIRED)
# Debian's FindOpenVDB.cmake asks for Boost's iostreams CMake package, which only its -dev
# package has (libopenvdb-dev does not pull it in); the shared library brings its own
# dependencies, so it is linked directly.
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
find_library(IMATH_LIBRARY Imath-3_1 REQUIRED)  # OpenVDB's headers use Imath's half (Vec3s is float)
find_package(TBB REQUIRED)

set(GEOM ${CMAKE_CURRENT_SOURCE_DIR}/../../src/geometry)
# gridsph's geometry code as the solver builds it; mesh_reader.cpp only for bounds() (it builds
# without Assimp when GRIDSPH_HAVE_ASSIMP is undefined), height_map.cpp because read_mesh uses it.
add_library(sdf_gridsph_geometry STATIC ${GEOM}/mesh_inside.cpp ${GEOM}/mesh_distance.cpp
            ${GEOM}/lattice_fill.cpp ${GEOM}/mesh_checks.cpp ${GEOM}/mesh_transform.cpp
            ${GEOM}/mesh_reader.cpp ${GEOM}/height_map.cpp)
target_include_directories(sdf_gridsph_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../../src)
target_link_libraries(sdf_gridsph_geometry PUBLIC OpenMP::OpenMP_CXX)

# One file per library, so that a change to one does not recompile the other's headers.
add_executable(sdf_compare sdf_compare.cpp sdf_cgal.cpp sdf_openvdb.cpp)
target_compile_options(sdf_compare PRIVATE -Wall -Wextra -Wno-unknown-pragmas)
target_link_libraries(sdf_compare PRIVATE sdf_gridsph_geometry CGAL::CGAL ${OPENVDB_LIBRARY} ${IMATH_LIBRARY} TBB::tbb OpenMP::OpenMP_CXX)
