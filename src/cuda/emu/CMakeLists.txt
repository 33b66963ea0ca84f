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
  signal.cpp)
target_include_directories(gridsph_cuda_emu_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(gridsph_cuda_emu_runtime PUBLIC cxx_std_20)
target_link_libraries(gridsph_cuda_emu_runtime PRIVATE OpenMP::OpenMP_CXX)
gridsph_warnings(gridsph_cuda_emu_runtime)
