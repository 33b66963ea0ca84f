cmake_minimum_required(VERSION 3.25)
project(gridsph VERSION 0.1.0 LANGUAGES CXX)

# ---- options --------------------------------------------------------------------------------
include(CheckLanguage)
check_language(CUDA)
if(CMAKE_CUDA_COMPILER)
  set(_cuda_default ON)
else()
  set(_cuda_default OFF)
endif()
option(GRIDSPH_CUDA "Build the CUDA backend (needs nvcc; runs only where a GPU is present)" ${_cuda_default})
option(GRIDSPH_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
# A binary that must start on another machine (scripts/gpu_carry.sh builds one for the GPU
# machine): the host code of every target, C++ and nvcc's host side alike, for x86-64-v3 (AVX2,
# FMA: every x86 server of the last decade) instead of -march=native, which on an AVX-512 build
# host makes a program that dies with SIGILL elsewhere. Overrides GRIDSPH_NATIVE.
option(GRIDSPH_PORTABLE "Compile host code for -march=x86-64-v3 instead of -march=native" OFF)
if(GRIDSPH_PORTABLE)
  set(GRIDSPH_MARCH -march=x86-64-v3)
elseif(GRIDSPH_NATIVE)
  set(GRIDSPH_MARCH -march=native)
else()
  set(GRIDSPH_MARCH "")
endif()
message(STATUS "gridsph: host code generation ${GRIDSPH_MARCH}")
option(GRIDSPH_TESTS "Build the tests" ON)
option(GRIDSPH_BENCH "Build the micro-benchmarks (Google Benchmark)" ON)
# A test configuration, not a backend of the program: the CUDA backend's sources compiled a second
# time as C++ against an emulated device (src/cuda/emu), so that the CUDA tests run without a GPU.
option(GRIDSPH_CUDA_EMULATION
  "Compile the CUDA backend's sources as C++ against an emulated device and run the CUDA tests on it" ON)
# The live view (gridsph run --view, gridsph view): GLFW, libepoxy, Dear ImGui and stb from
# Debian (scripts/install_deps.sh); on by default when all of them are found.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GLFW3 QUIET IMPORTED_TARGET glfw3)
pkg_check_modules(EPOXY QUIET IMPORTED_TARGET epoxy)
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
pkg_check_modules(STB QUIET IMPORTED_TARGET stb)
if(GLFW3_FOUND AND EPOXY_FOUND AND IMGUI_FOUND AND STB_FOUND)
  set(_view_default ON)
else()
  set(_view_default OFF)
endif()
option(GRIDSPH_VIEW "Build the OpenGL live view (needs glfw3, epoxy, imgui, stb)" ${_view_default})

# MPI domain decomposition (mpirun -np N gridsph run): on when an MPI is found (Debian's
# libopenmpi-dev, installed by scripts/install_deps.sh; MPICH or a cluster's MPI work too).
find_package(MPI QUIET COMPONENTS CXX)
option(GRIDSPH_MPI "Build the MPI domain decomposition (needs an MPI)" ${MPI_CXX_FOUND})

# AddressSanitizer + UndefinedBehaviorSanitizer on every host C++ target (scripts/sanitize.sh):
# gridsph_lib, the program, the tests, the emulated CUDA device and the backend compiled against
# it. A test configuration: the nvcc-built backend cannot be instrumented, so it is refused.
option(GRIDSPH_SANITIZE "Build the host C++ targets with -fsanitize=address,undefined" OFF)
if(GRIDSPH_SANITIZE)
  if(GRIDSPH_CUDA)
    message(FATAL_ERROR "GRIDSPH_SANITIZE needs -DGRIDSPH_CUDA=OFF (nvcc code is not instrumented)")
  endif()
  set(_gridsph_sanitize -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:${_gridsph_sanitize}>")
  add_link_options("$<$<LINK_LANGUAGE:CXX>:${_gridsph_sanitize}>")
endif()
message(STATUS "gridsph: sanitizers (GRIDSPH_SANITIZE) ${GRIDSPH_SANITIZE}")

# The Python module (import gridsph: python/): pybind11 from Debian (pybind11-dev), built with
# Debian's /usr/bin/python3 where it exists (another python3 first on PATH may lack its numpy);
# on by default when pybind11 is found.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
option(GRIDSPH_PYTHON "Build the Python module (import gridsph; needs pybind11-dev)" ${pybind11_FOUND})
if(GRIDSPH_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "GRIDSPH_PYTHON is on but pybind11 was not found (apt-get install pybind11-dev)")
endif()
# A Python extension is a shared library: every library it links (gridsph_lib, the CUDA backend
# or its stand-in) is compiled position-independent. The program links the same objects, so the
# program and the module compute with the very same code (bit-identical results). On in every
# build, with or without the module: the quick start's build (scripts/build.sh --program, before
# the tests' packages bring pybind11) and the tests' build then share the same objects in build/
# instead of compiling everything again (its cost on the program's speed was not measurable).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
message(STATUS "gridsph: Python module (GRIDSPH_PYTHON) ${GRIDSPH_PYTHON}")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

include(cmake/warnings.cmake)
if(GRIDSPH_TESTS)
  enable_testing()  # before the libraries: src/cuda/emu registers tests of its own
endif()

# ---- libraries ------------------------------------------------------------------------------
# core: header-only physics shared by every backend.
add_library(gridsph_core INTERFACE)
target_include_directories(gridsph_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# host: everything but the backends' kernels (case files, output, measurements, run loop).
file(GLOB GRIDSPH_HOST_SOURCES CONFIGURE_DEPENDS
  src/case/*.cpp src/io/*.cpp src/measure/*.cpp src/run/*.cpp src/cpu/*.cpp src/particles/*.cpp)
# The decomposition's arithmetic needs no MPI (gridsph check --ranks N prints it in any build).
list(APPEND GRIDSPH_HOST_SOURCES src/mpi/decomposition.cpp src/mpi/decomposition_plan.cpp)
add_library(gridsph_lib STATIC ${GRIDSPH_HOST_SOURCES})
target_link_libraries(gridsph_lib PUBLIC gridsph_core OpenMP::OpenMP_CXX fmt::fmt
                      nlohmann_json::nlohmann_json PkgConfig::TOMLPP)
target_compile_definitions(gridsph_lib PUBLIC GRIDSPH_VERSION="${PROJECT_VERSION}")
# The CPU's pair loops without FMA contraction: their SIMD body and scalar tail then round alike,
# so a decomposed run is bit-identical to one process (src/cpu/row_chunks.hpp; costs 4-13 %).
set_source_files_properties(src/cpu/cpu_solver.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
gridsph_warnings(gridsph_lib)
if(GRIDSPH_MARCH)
  target_compile_options(gridsph_lib PUBLIC $<$<COMPILE_LANGUAGE:CXX>:${GRIDSPH_MARCH}>)
endif()
# bench and run.json name the build's host code (src/run/cpu_facts.cpp).
if(GRIDSPH_MARCH)
  set(_host_arch "${GRIDSPH_MARCH}")
else()
  set(_host_arch "the compiler's default target")
endif()
set_source_files_properties(src/run/cpu_facts.cpp PROPERTIES COMPILE_DEFINITIONS "GRIDSPH_HOST_ARCH=\"${_host_arch}\"")
# sqrt without errno and FP ops without trap semantics: the compiler may then inline square roots
# and if-convert the kernel's branches (measured: the neighbour loops ~1.5x faster). Neither flag
# changes a rounded result: no reassociation, no fast-math.
target_compile_options(gridsph_lib PUBLIC $<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno -fno-trapping-math>)

# The CUDA backend library a program links (see src/cuda/CMakeLists.txt): the real one, or the
# stand-in that reports "no CUDA backend". gridsph_lib calls it (run/make_solver.cpp) without
# linking it, so each program picks exactly one: link it after gridsph_lib.
add_subdirectory(src/cuda)
if(GRIDSPH_CUDA)
  set(GRIDSPH_CUDA_BACKEND gridsph_cuda)
else()
  set(GRIDSPH_CUDA_BACKEND gridsph_cuda_none)
endif()

if(GRIDSPH_VIEW)
  add_subdirectory(src/view)
endif()
if(GRIDSPH_MPI)
  add_library(gridsph_mpi STATIC src/mpi/mpi_comm.cpp src/mpi/halo_exchange.cpp src/mpi/mpi_group.cpp)
  target_link_libraries(gridsph_mpi PUBLIC gridsph_lib MPI::MPI_CXX)
  target_compile_definitions(gridsph_mpi PUBLIC GRIDSPH_HAVE_MPI=1)
  gridsph_warnings(gridsph_mpi)
endif()
# HDF5 frames ([output] format = "hdf5", io/vtkhdf_writer.hpp): Debian's libhdf5-openmpi-dev, so
# that the processes of a decomposed run write one file together; a build without MPI takes a
# serial HDF5 (libhdf5-dev) or none, so that it links no MPI library.
if(GRIDSPH_MPI)
  pkg_check_modules(HDF5 QUIET IMPORTED_TARGET hdf5-openmpi)
endif()
if(NOT HDF5_FOUND)
  pkg_check_modules(HDF5 QUIET IMPORTED_TARGET hdf5-serial)
endif()
option(GRIDSPH_HDF5 "Write HDF5 (VTKHDF) frames (needs libhdf5-openmpi-dev or libhdf5-dev)" ${HDF5_FOUND})
if(GRIDSPH_HDF5)
  if(NOT HDF5_FOUND)
    message(FATAL_ERROR "GRIDSPH_HDF5 is on but no HDF5 was found (apt-get install libhdf5-openmpi-dev)")
  endif()
  target_link_libraries(gridsph_lib PRIVATE PkgConfig::HDF5)
  set_source_files_properties(src/io/vtkhdf_writer.cpp src/io/vtkhdf_reader.cpp
                              PROPERTIES COMPILE_DEFINITIONS GRIDSPH_HAVE_HDF5=1)
endif()
# Mesh geometry ([[geometry]] in a case: STL, OBJ, PLY) read through Debian's libassimp-dev; a
# build without it still reads every other case, and a [[geometry]] part says why it cannot.
pkg_check_modules(ASSIMP QUIET IMPORTED_TARGET assimp)
option(GRIDSPH_ASSIMP "Read mesh files for [[geometry]] parts (needs libassimp-dev)" ${ASSIMP_FOUND})
if(GRIDSPH_ASSIMP AND NOT ASSIMP_FOUND)
  message(FATAL_ERROR "GRIDSPH_ASSIMP is on but Assimp was not found (apt-get install libassimp-dev)")
endif()
add_subdirectory(src/geometry)
target_link_libraries(gridsph_lib PUBLIC gridsph_geometry)
message(STATUS "gridsph: mesh geometry (GRIDSPH_ASSIMP) ${GRIDSPH_ASSIMP}")
message(STATUS "gridsph: MPI (GRIDSPH_MPI) ${GRIDSPH_MPI}")
message(STATUS "gridsph: HDF5 frames (GRIDSPH_HDF5) ${GRIDSPH_HDF5} ${HDF5_MODULE_NAME}")
message(STATUS "gridsph: live view (GRIDSPH_VIEW) ${GRIDSPH_VIEW}")

# ---- program --------------------------------------------------------------------------------
# The command line's sources are compiled once, into an object library: the gridsph program
# links them with its CUDA backend, and the test build's gridsph_emulated (tests/CMakeLists.txt)
# with the emulated one. They never see a backend's headers (run/make_solver.hpp is the seam).
file(GLOB GRIDSPH_APP_SOURCES CONFIGURE_DEPENDS apps/gridsph/*.cpp)
add_library(gridsph_app_objects OBJECT ${GRIDSPH_APP_SOURCES})
target_link_libraries(gridsph_app_objects PUBLIC gridsph_lib CLI11::CLI11)
if(GRIDSPH_VIEW)
  target_link_libraries(gridsph_app_objects PUBLIC gridsph_view)
  target_compile_definitions(gridsph_app_objects PUBLIC GRIDSPH_HAVE_VIEW=1)
endif()
if(GRIDSPH_MPI)
  target_link_libraries(gridsph_app_objects PUBLIC gridsph_mpi)
endif()
gridsph_warnings(gridsph_app_objects)
add_executable(gridsph)
target_link_libraries(gridsph PRIVATE gridsph_app_objects gridsph_lib ${GRIDSPH_CUDA_BACKEND})

if(GRIDSPH_PYTHON)
  add_subdirectory(python)
endif()

# ---- tests and benchmarks -------------------------------------------------------------------
if(GRIDSPH_TESTS)
  add_subdirectory(tests)
endif()
if(GRIDSPH_BENCH)
  add_subdirectory(bench)
endif()
