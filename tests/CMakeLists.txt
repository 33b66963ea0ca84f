find_package(GTest REQUIRED)
include(GoogleTest)

# Every *_test.cpp below tests/ is compiled once and linked into two programs (see
# tests/support/backends.hpp); ctest lists each test separately.
#   gridsph_tests      the CPU backend, and the CUDA backend where a real device is present
#   gridsph_tests_emu  the CUDA backend's own code on the emulated device (GRIDSPH_CUDA_EMULATION);
#                      only the CUDA runs (names containing "Cuda"), listed as emu.<name>
file(GLOB_RECURSE GRIDSPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT GRIDSPH_VIEW)  # tests/view/ tests the view library (the window itself: cli/test_view.py)
  list(FILTER GRIDSPH_TEST_SOURCES EXCLUDE REGEX "/view/[^/]*_test\\.cpp$")
endif()
if(NOT GRIDSPH_HDF5)  # unit/io_vtkhdf_test.cpp reads the frames with HDF5 itself
  list(FILTER GRIDSPH_TEST_SOURCES EXCLUDE REGEX "/io_vtkhdf_test\\.cpp$")
endif()
if(NOT GRIDSPH_ASSIMP)  # the mesh tests read the meshes they write (a build without Assimp cannot)
  list(FILTER GRIDSPH_TEST_SOURCES EXCLUDE REGEX "/geometry_[^/]*_test\\.cpp$")
endif()
add_library(gridsph_test_objects OBJECT ${GRIDSPH_TEST_SOURCES} support/backends.cpp support/source_files.cpp
            support/gauges_reference.cpp)
target_link_libraries(gridsph_test_objects PUBLIC gridsph_lib GTest::gtest)
target_include_directories(gridsph_test_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gridsph_test_objects PUBLIC
  GRIDSPH_COMPILED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"  # the fallback of support/source_files.hpp only
  GRIDSPH_BINARY="$<TARGET_FILE:gridsph>")
gridsph_warnings(gridsph_test_objects)
if(GRIDSPH_HDF5)
  target_link_libraries(gridsph_test_objects PUBLIC PkgConfig::HDF5)
endif()
if(GRIDSPH_VIEW)
  target_link_libraries(gridsph_test_objects PUBLIC gridsph_view)
endif()

add_executable(gridsph_tests support/main_host.cpp)
target_link_libraries(gridsph_tests PRIVATE gridsph_test_objects gridsph_lib ${GRIDSPH_CUDA_BACKEND} GTest::gtest)
add_dependencies(gridsph_tests gridsph)
# scripts/test.sh runs ctest -j nproc. The Martin & Moyce validation runs (thousands of steps, a
# minute or more each) run alone: two of them side by side, with the emulated device's OpenMP
# teams spinning on the same cores, took 3x as long each (measured: 1,033 s in all against 392 s).
# Every test that runs beside another gets one OpenMP thread (OMP_NUM_THREADS=1; a test that
# sets its own thread count keeps it): two 2-thread teams on two cores wait for each other at
# every barrier, spinning. On CI that made a 3 s still-water run take 597 s and a 27 s
# Poiseuille run time out at 900 s. The tests that run alone keep every core.
set(_one_thread ENVIRONMENT OMP_NUM_THREADS=1)
set(_long_runs "*MartinMoyce*")
gtest_discover_tests(gridsph_tests NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 TEST_FILTER "-${_long_runs}"
                     PROPERTIES TIMEOUT 900 ${_one_thread})
gtest_discover_tests(gridsph_tests NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 TEST_FILTER "${_long_runs}"
                     PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

if(TARGET gridsph_cuda_emu)
  add_executable(gridsph_tests_emu support/main_emulated.cpp)
  target_link_libraries(gridsph_tests_emu PRIVATE gridsph_test_objects gridsph_lib gridsph_cuda_emu GTest::gtest)
  add_dependencies(gridsph_tests_emu gridsph)
  # The long runs (validation, rest, the dam break through its impact: thousands of steps) run
  # with the device's host-access protection off (GRIDSPH_EMU_PROTECT=0: no mprotect per
  # launch, ~20x faster launches); every other CUDA test keeps it on.
  set(_emu_long "*MartinMoyce*:*HydrostaticTankStaysAtRest*:*DamBreakThroughWallImpact*")
  gtest_discover_tests(gridsph_tests_emu TEST_PREFIX "emu." NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60
                       TEST_FILTER "*Cuda*-${_emu_long}"
                       PROPERTIES TIMEOUT 900 LABELS emulated ${_one_thread})
  gtest_discover_tests(gridsph_tests_emu TEST_PREFIX "emu." NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60
                       TEST_FILTER "${_emu_long}"
                       PROPERTIES TIMEOUT 900 LABELS emulated RUN_SERIAL TRUE ENVIRONMENT GRIDSPH_EMU_PROTECT=0)
endif()

# The gridsph program itself with its CUDA backend on the emulated device: the MPI tests run
# `mpirun -np 2 gridsph_emulated run --backend cuda`, the GPU ranks' path (halo selection and
# packing on the device, staging through pinned memory), and the view tests its live view through
# the host. A test program, never installed.
if(TARGET gridsph_cuda_emu)
  add_executable(gridsph_emulated)  # the program's own objects (CMakeLists.txt), another backend
  target_link_libraries(gridsph_emulated PRIVATE gridsph_app_objects gridsph_lib gridsph_cuda_emu)
endif()

# Python tests (tests/**/test_*.py) run with Debian's python3, which has python3-vtk9 and
# matplotlib; each gets the program's path in GRIDSPH_BIN.
file(GLOB_RECURSE GRIDSPH_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
list(FILTER GRIDSPH_PY_TESTS EXCLUDE REGEX "/mpi/[^/]*\\.py$")  # below, with mpirun
list(FILTER GRIDSPH_PY_TESTS EXCLUDE REGEX "/python/[^/]*\\.py$")  # below, with pytest
foreach(py ${GRIDSPH_PY_TESTS})
  get_filename_component(name ${py} NAME_WE)
  add_test(NAME py.${name} COMMAND /usr/bin/python3 ${py})
  set(_py_env "GRIDSPH_BIN=$<TARGET_FILE:gridsph>" "GRIDSPH_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "OMP_NUM_THREADS=1")
  if(TARGET gridsph_emulated)
    list(APPEND _py_env "GRIDSPH_EMULATED_BIN=$<TARGET_FILE:gridsph_emulated>")
  endif()
  set_tests_properties(py.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT "${_py_env}")
endforeach()

# The Python module's tests (tests/python/test_*.py): pytest (Debian's python3-pytest), one ctest
# test per file, importing the build tree's package (PYTHONPATH=<build>/python).
if(TARGET _gridsph)
  file(GLOB GRIDSPH_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(py ${GRIDSPH_PYTHON_TESTS})
    get_filename_component(name ${py} NAME_WE)
    add_test(NAME python.${name} COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${py}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 600 LABELS python ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRIDSPH_BIN=$<TARGET_FILE:gridsph>;GRIDSPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1")
  endforeach()
endif()

# MPI tests (tests/mpi/test_*.py): mpirun -np 1..4 --oversubscribe, one OpenMP thread per rank.
# OpenMPI refuses to run as root unless told (CI runs as root).
if(GRIDSPH_MPI)
  file(GLOB GRIDSPH_MPI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_*.py)
  set(_mpi_env "GRIDSPH_BIN=$<TARGET_FILE:gridsph>" "GRIDSPH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "MPIEXEC=${MPIEXEC_EXECUTABLE}" "OMP_NUM_THREADS=1"
      "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" "OMPI_MCA_rmaps_base_oversubscribe=1")
  if(TARGET gridsph_emulated)
    list(APPEND _mpi_env "GRIDSPH_EMULATED_BIN=$<TARGET_FILE:gridsph_emulated>")
  endif()
  foreach(py ${GRIDSPH_MPI_TESTS})
    get_filename_component(name ${py} NAME_WE)
    add_test(NAME mpi.${name} COMMAND /usr/bin/python3 ${py})
    set_tests_properties(mpi.${name} PROPERTIES TIMEOUT 1200 LABELS mpi RUN_SERIAL TRUE ENVIRONMENT "${_mpi_env}")
  endforeach()
endif()

# The GPU machine's one script (bench/cuda_bench.sh) rehearsed end to end on the emulated device,
# its small matrix: its files under $OUT, its parts' time limits, its test filter (tests/device/).
# Not in a sanitizer build: it tests the script, not memory safety, and scripts/sanitize.sh builds
# only the test programs.
if(TARGET gridsph_emulated AND TARGET gridsph_tests_emu AND NOT GRIDSPH_SANITIZE)
  add_test(NAME device.cuda_bench_rehearsal COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/device/check_cuda_bench.py)
  set_tests_properties(device.cuda_bench_rehearsal PROPERTIES TIMEOUT 700 LABELS emulated RUN_SERIAL TRUE
    ENVIRONMENT "GRIDSPH_BIN=$<TARGET_FILE:gridsph_emulated>;GRIDSPH_TESTS=$<TARGET_FILE:gridsph_tests_emu>;GRIDSPH_HOST_TESTS=$<TARGET_FILE:gridsph_tests>;GRIDSPH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The bundle that scripts/gpu_carry.sh makes for the GPU machine starts without the project's
# libraries and source tree. It builds the CUDA backend with nvcc for sm_90 in a build tree of its
# own (minutes on two cores; incremental afterwards), so it is registered only on request.
# On wherever nvcc is found, so CI runs it: it is also the build of the CUDA code that the GPU
# machine will run (x86-64-v3 host code, sm_90).
if(CMAKE_CUDA_COMPILER AND NOT GRIDSPH_SANITIZE)  # not again in scripts/sanitize.sh's build
  set(_carry_default ON)
else()
  set(_carry_default OFF)
endif()
option(GRIDSPH_CARRY_TEST "Register the test of scripts/gpu_carry.sh's bundle (builds it with nvcc)" ${_carry_default})
if(GRIDSPH_CARRY_TEST)
  if(NOT CMAKE_CUDA_COMPILER)
    message(FATAL_ERROR "GRIDSPH_CARRY_TEST needs nvcc (/usr/local/cuda/bin)")
  endif()
  add_test(NAME device.gpu_carry COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/device/check_gpu_carry.sh
                                         ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/carry-test)
  # Not alone at the end, where it took 556 s of a cold CI run with a core often idle (configure,
  # links, the bundle's checks run on one core): it starts first (COST) and runs beside the
  # one-thread tests. Its build is nice'd (scripts/gpu_carry.sh), so they keep their pace.
  set_tests_properties(device.gpu_carry PROPERTIES TIMEOUT 3600 LABELS carry COST 10000)
endif()
