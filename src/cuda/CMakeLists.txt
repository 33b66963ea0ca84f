# The CUDA backend: a static library of kernels and their host-side drivers. It depends on the
# header-only core (src/) and on the CUDA runtime, never on gridsph_lib (gridsph_lib links it).
if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
  # sm_90 machine code for the H100, plus compute_75 PTX that the driver JIT-compiles elsewhere.
  set(CMAKE_CUDA_ARCHITECTURES "75-virtual;90-real")
endif()
enable_language(CUDA)
find_package(CUDAToolkit REQUIRED)

file(GLOB GRIDSPH_CUDA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cu)
add_library(gridsph_cuda STATIC ${GRIDSPH_CUDA_SOURCES})
set_target_properties(gridsph_cuda PROPERTIES
  CUDA_STANDARD 17
  CUDA_STANDARD_REQUIRED ON
  CUDA_EXTENSIONS OFF
  CUDA_SEPARABLE_COMPILATION OFF
  POSITION_INDEPENDENT_CODE ON)
target_include_directories(gridsph_cuda PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gridsph_cuda PUBLIC CUDA::cudart_static PRIVATE fmt::fmt)
# Host code of the .cu files (HostParticles::init, fill_snapshot, ...) must round exactly as the
# CPU backend's, so it gets the host C++ targets' code generation: -march=native where they have
# it, and GCC's default FMA contraction of the GNU dialect (nvcc passes -std=c++17 to g++).
set(_gridsph_cuda_host_flags -ffp-contract=fast)
if(GRIDSPH_NATIVE)
  list(APPEND _gridsph_cuda_host_flags -march=native)
endif()
list(JOIN _gridsph_cuda_host_flags "," _gridsph_cuda_host_joined)
target_compile_options(gridsph_cuda PRIVATE
  $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-Wall,-Wextra,${_gridsph_cuda_host_joined}>)
