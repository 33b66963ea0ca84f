# The emulated CUDA device: host stand-ins for the CUDA runtime calls and CUB algorithms the
# backend uses, so its .cu sources can also be compiled as plain C++ and run on machines without
# a GPU. include/ holds the stand-in headers (cuda_runtime.h, cub/...): it must be on the include
# path of host C++ builds of the backend only, never on an nvcc one (the headers refuse nvcc).
add_library(gridsph_cuda_emu_runtime STATIC
  emu_runtime.cpp
  errors.cpp
  memory.cpp
  checks.cpp
  host_maps.cpp
  launch.cpp
  signal.cpp
  streams_events.cpp)
target_include_directories(gridsph_cuda_emu_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(gridsph_cuda_emu_runtime PUBLIC cxx_std_20)
target_link_libraries(gridsph_cuda_emu_runtime PRIVATE OpenMP::OpenMP_CXX)
gridsph_warnings(gridsph_cuda_emu_runtime)

# CUDA-OpenGL buffer interop (include/cuda_gl_interop.h), for builds with the live view: the GL
# calls go through libepoxy, as the view's own do.
if(GRIDSPH_VIEW)
  add_library(gridsph_cuda_emu_gl STATIC gl_interop.cpp)
  target_link_libraries(gridsph_cuda_emu_gl PUBLIC gridsph_cuda_emu_runtime PRIVATE PkgConfig::EPOXY)
  gridsph_warnings(gridsph_cuda_emu_gl)
endif()

if(GRIDSPH_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(gridsph_emu_runtime_tests
    tests/emu_runtime_test.cpp
    tests/emu_launch_test.cpp
    tests/emu_memory_test.cpp
    tests/emu_cub_test.cpp
    tests/emu_death_test.cpp)
  # gridsph_core for src/ on the include path (cuda/launch.cuh).
  target_link_libraries(gridsph_emu_runtime_tests PRIVATE gridsph_cuda_emu_runtime gridsph_core OpenMP::OpenMP_CXX
                        GTest::gtest_main)
  gridsph_warnings(gridsph_emu_runtime_tests)
  gtest_discover_tests(gridsph_emu_runtime_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  if(TARGET gridsph_cuda_emu_gl)  # against Mesa's software GL through EGL (no display needed)
    add_executable(gridsph_emu_gl_tests tests/emu_gl_interop_test.cpp)
    target_link_libraries(gridsph_emu_gl_tests PRIVATE gridsph_cuda_emu_gl gridsph_core PkgConfig::EPOXY
                          GTest::gtest_main)
    gridsph_warnings(gridsph_emu_gl_tests)
    gtest_discover_tests(gridsph_emu_gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()

  # cuda/launch.cuh must compile under nvcc too (the GPU build), and the stand-in headers must
  # refuse to be part of one. Only compiled, never run: no GPU needed.
  if(CMAKE_CUDA_COMPILER)
    set(GRIDSPH_EMU_NVCC ${CMAKE_CUDA_COMPILER})
  else()
    find_program(GRIDSPH_EMU_NVCC nvcc HINTS /usr/local/cuda/bin)
  endif()
  if(GRIDSPH_EMU_NVCC)
    set(_check ${CMAKE_CURRENT_SOURCE_DIR}/tests/launch_nvcc_check.cu)
    add_test(NAME CudaEmuLaunchHelperCompilesUnderNvcc
             COMMAND ${GRIDSPH_EMU_NVCC} -std=c++17 --expt-relaxed-constexpr -Xcompiler=-Wall,-Wextra,-Werror
                     -I${PROJECT_SOURCE_DIR}/src -c ${_check}
                     -o ${CMAKE_CURRENT_BINARY_DIR}/launch_nvcc_check.o)
    add_test(NAME CudaEmuHeadersRefuseNvcc
             COMMAND ${GRIDSPH_EMU_NVCC} -std=c++17 -I${CMAKE_CURRENT_SOURCE_DIR}/include -I${PROJECT_SOURCE_DIR}/src -c ${_check}
                     -o ${CMAKE_CURRENT_BINARY_DIR}/launch_nvcc_refused.o)
    set_tests_properties(CudaEmuLaunchHelperCompilesUnderNvcc CudaEmuHeadersRefuseNvcc PROPERTIES TIMEOUT 300)
    set_tests_properties(CudaEmuHeadersRefuseNvcc PROPERTIES
      PASS_REGULAR_EXPRESSION "must not be on an nvcc include path")
  endif()
endif()
