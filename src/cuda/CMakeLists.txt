# The CUDA backend's libraries. Each defines the functions of cuda_solver.hpp; a program links
# exactly one of them (GRIDSPH_CUDA_BACKEND below for the program, the emulated one for its tests):
#   gridsph_cuda       the real backend, built by nvcc (GRIDSPH_CUDA)
#   gridsph_cuda_none  the stand-in of a build without CUDA: --backend cuda fails clearly
#   gridsph_cuda_emu   the same .cu sources compiled as C++ against the emulated device
#                      (src/cuda/emu, GRIDSPH_CUDA_EMULATION): a test configuration, never
#                      linked into the gridsph program
# None depends on gridsph_lib: the solver base and the physics are header-only.

# One translation unit per precision policy, generated from the policy list.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/policy_list.hpp)
file(READ ${PROJECT_SOURCE_DIR}/src/core/policy_list.hpp _policy_text)
string(REGEX MATCHALL "\n  X\\([A-Za-z0-9_]+\\)" _policy_entries "${_policy_text}")
set(GRIDSPH_POLICIES "")
foreach(entry ${_policy_entries})
  string(REGEX REPLACE "^\n  X\\(([A-Za-z0-9_]+)\\)$" "\\1" name "${entry}")
  list(APPEND GRIDSPH_POLICIES ${name})
endforeach()
list(LENGTH GRIDSPH_POLICIES _npolicies)
if(_npolicies LESS 1)
  message(FATAL_ERROR "no X(Policy) lines found in src/core/policy_list.hpp")
endif()
set(GRIDSPH_CUDA_POLICY_SOURCES "")
set(GRIDSPH_CUDA_EMU_WRAPPERS "")
foreach(GRIDSPH_POLICY ${GRIDSPH_POLICIES})
  set(_cu ${CMAKE_CURRENT_BINARY_DIR}/cuda_solver_${GRIDSPH_POLICY}.cu)
  configure_file(cuda_solver_policy.cu.in ${_cu} @ONLY)
  list(APPEND GRIDSPH_CUDA_POLICY_SOURCES ${_cu})
  # The emulated build compiles the very same file as C++ through a one-line wrapper.
  set(_emu ${CMAKE_CURRENT_BINARY_DIR}/cuda_solver_${GRIDSPH_POLICY}.emu.cpp)
  file(CONFIGURE OUTPUT ${_emu} CONTENT "// Generated: ${_cu} compiled as C++ against the emulated device.\n#include \"${_cu}\"\n")
  list(APPEND GRIDSPH_CUDA_EMU_WRAPPERS ${_emu})
endforeach()
set(_emu_switch ${CMAKE_CURRENT_BINARY_DIR}/cuda_solver.emu.cpp)
file(CONFIGURE OUTPUT ${_emu_switch} CONTENT
  "// Generated: src/cuda/cuda_solver.cu compiled as C++ against the emulated device.\n#include \"${CMAKE_CURRENT_SOURCE_DIR}/cuda_solver.cu\"\n")
list(APPEND GRIDSPH_CUDA_EMU_WRAPPERS ${_emu_switch})
# CUDA-OpenGL interop for the live view's device frames: the real one where the view is built
# (its header needs GL), a stand-in that says it is not built otherwise.
if(GRIDSPH_VIEW)
  set(_gl_link ${CMAKE_CURRENT_BINARY_DIR}/gl_buffer_link.emu.cpp)
  file(CONFIGURE OUTPUT ${_gl_link} CONTENT
    "// Generated: src/cuda/gl_buffer_link.cu compiled as C++ against the emulated device.\n#include \"${CMAKE_CURRENT_SOURCE_DIR}/gl_buffer_link.cu\"\n")
  set(GRIDSPH_CUDA_GL_SOURCE gl_buffer_link.cu)
else()
  set(_gl_link ${CMAKE_CURRENT_SOURCE_DIR}/gl_buffer_link_none.cpp)
  set(GRIDSPH_CUDA_GL_SOURCE gl_buffer_link_none.cpp)
endif()
list(APPEND GRIDSPH_CUDA_EMU_WRAPPERS ${_gl_link})

if(GRIDSPH_CUDA)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    # sm_90 machine code for the H100, plus compute_75 PTX that the driver JIT-compiles elsewhere.
    set(CMAKE_CUDA_ARCHITECTURES "75-virtual;90-real")
  endif()
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
  add_library(gridsph_cuda STATIC cuda_solver.cu ${GRIDSPH_CUDA_GL_SOURCE} ${GRIDSPH_CUDA_POLICY_SOURCES})
  set_target_properties(gridsph_cuda PROPERTIES
    CUDA_STANDARD 17
    CUDA_STANDARD_REQUIRED ON
    CUDA_EXTENSIONS OFF
    CUDA_SEPARABLE_COMPILATION OFF
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(gridsph_cuda PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(gridsph_cuda PUBLIC CUDA::cudart_static fmt::fmt)
  # Host code of the .cu files (HostParticles::init, fill_snapshot, ...) must round exactly as the
  # CPU backend's, so it gets the host C++ targets' code generation: -march=native where they have
  # it (x86-64-v3 in a portable build), and GCC's default FMA contraction of the GNU dialect (nvcc
  # passes -std=c++17 to g++).
  set(_gridsph_cuda_host_flags -ffp-contract=fast)
  if(GRIDSPH_MARCH)
    list(APPEND _gridsph_cuda_host_flags ${GRIDSPH_MARCH})
  endif()
  list(JOIN _gridsph_cuda_host_flags "," _gridsph_cuda_host_joined)
  target_compile_options(gridsph_cuda PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-Wall,-Wextra,${_gridsph_cuda_host_joined}>)
else()
  add_library(gridsph_cuda_none STATIC cuda_unavailable.cpp)
  target_include_directories(gridsph_cuda_none PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(gridsph_cuda_none PUBLIC fmt::fmt)
  gridsph_warnings(gridsph_cuda_none)
endif()

if(GRIDSPH_CUDA_EMULATION)
  add_subdirectory(emu)
  add_library(gridsph_cuda_emu STATIC ${GRIDSPH_CUDA_EMU_WRAPPERS})
  target_include_directories(gridsph_cuda_emu PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(gridsph_cuda_emu PUBLIC gridsph_cuda_emu_runtime fmt::fmt OpenMP::OpenMP_CXX)
  if(GRIDSPH_VIEW)
    target_link_libraries(gridsph_cuda_emu PUBLIC gridsph_cuda_emu_gl)
  endif()
  gridsph_warnings(gridsph_cuda_emu)
  if(GRIDSPH_MARCH)
    target_compile_options(gridsph_cuda_emu PRIVATE ${GRIDSPH_MARCH})
  endif()
  target_compile_options(gridsph_cuda_emu PRIVATE -fno-math-errno -fno-trapping-math)
endif()
