# import gridsph: the package python/gridsph (pure Python) with the extension _gridsph beside it,
# both put in <build>/python/gridsph, so that PYTHONPATH=<build>/python imports the build tree.
# The bindings are compiled once (an object library) and linked into each module; only
# module.cpp, which names the module, is compiled per module.
file(GLOB GRIDSPH_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM GRIDSPH_PY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/module.cpp)
add_library(gridsph_py_objects OBJECT ${GRIDSPH_PY_SOURCES})
target_link_libraries(gridsph_py_objects PUBLIC pybind11::module pybind11::lto gridsph_lib)
set_target_properties(gridsph_py_objects PROPERTIES CXX_VISIBILITY_PRESET hidden)
gridsph_warnings(gridsph_py_objects)
pybind11_add_module(_gridsph src/module.cpp $<TARGET_OBJECTS:gridsph_py_objects>)
# Its backend as the program's: the CUDA one, or the stand-in that reports "no CUDA backend".
target_link_libraries(_gridsph PRIVATE gridsph_lib ${GRIDSPH_CUDA_BACKEND})
gridsph_warnings(_gridsph)
set(GRIDSPH_PY_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/gridsph)
set_target_properties(_gridsph PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRIDSPH_PY_PACKAGE_DIR})

# The same module with the CUDA backend compiled against the emulated device (src/cuda/emu): the
# tests run the cuda backend behind the Python API without a GPU. A test configuration, never
# installed.
if(TARGET gridsph_cuda_emu)
  pybind11_add_module(_gridsph_emulated src/module.cpp $<TARGET_OBJECTS:gridsph_py_objects>)
  target_compile_definitions(_gridsph_emulated PRIVATE GRIDSPH_PY_MODULE=_gridsph_emulated)
  target_link_libraries(_gridsph_emulated PRIVATE gridsph_lib gridsph_cuda_emu)
  gridsph_warnings(_gridsph_emulated)
  set_target_properties(_gridsph_emulated PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRIDSPH_PY_PACKAGE_DIR})
endif()

# The package's Python files, copied next to the extension at build time.
file(GLOB GRIDSPH_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gridsph/*.py)
set(_copied)
foreach(f ${GRIDSPH_PY_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${GRIDSPH_PY_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${f} ${GRIDSPH_PY_PACKAGE_DIR}/${name}
                     DEPENDS ${f} VERBATIM)
  list(APPEND _copied ${GRIDSPH_PY_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(gridsph_python_files ALL DEPENDS ${_copied})
add_dependencies(_gridsph gridsph_python_files)
if(TARGET _gridsph_emulated)
  add_dependencies(_gridsph_emulated gridsph_python_files)
endif()

# cmake --install: into the Python's site-packages under the install prefix (Debian's python3
# looks in /usr/local/lib/python3.X/dist-packages for the default prefix /usr/local).
set(GRIDSPH_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the gridsph package (relative: under CMAKE_INSTALL_PREFIX)")
install(TARGETS _gridsph LIBRARY DESTINATION ${GRIDSPH_PYTHON_INSTALL_DIR}/gridsph COMPONENT python)
install(FILES ${GRIDSPH_PY_FILES} DESTINATION ${GRIDSPH_PYTHON_INSTALL_DIR}/gridsph COMPONENT python)
