# Meshes for the case files' [[geometry]] parts: reading (Assimp, optional like HDF5: without it
# the library builds and read_mesh says meshes cannot be read), topology checks, inside tests by
# ray parity and distances to the surface, and filling the case's lattice from them. Host code.
add_library(gridsph_geometry STATIC mesh_reader.cpp mesh_transform.cpp mesh_checks.cpp mesh_inside.cpp
            mesh_distance.cpp lattice_fill.cpp height_map.cpp)
target_include_directories(gridsph_geometry PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gridsph_geometry PUBLIC OpenMP::OpenMP_CXX)
gridsph_warnings(gridsph_geometry)
if(GRIDSPH_ASSIMP)
  target_link_libraries(gridsph_geometry PRIVATE PkgConfig::ASSIMP)
  set_source_files_properties(mesh_reader.cpp PROPERTIES COMPILE_DEFINITIONS GRIDSPH_HAVE_ASSIMP=1)
endif()
