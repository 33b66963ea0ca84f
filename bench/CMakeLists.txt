find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB GRIDSPH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
  if(GRIDSPH_BENCH_SOURCES)
    add_executable(gridsph_microbench ${GRIDSPH_BENCH_SOURCES})
    target_link_libraries(gridsph_microbench PRIVATE gridsph_lib ${GRIDSPH_CUDA_BACKEND} benchmark::benchmark_main)
  endif()
endif()
# The cluster-pair comparison calls the CPU solver's row loops: the same code generation as
# src/cpu/cpu_solver.cpp (no FMA contraction), so that it times what the solver runs.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cluster_pair_bench.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# One frame's write time per format (bench/frame_write.cpp); with MPI, each process writes its share.
add_executable(gridsph_frame_write frame_write.cpp)
target_link_libraries(gridsph_frame_write PRIVATE gridsph_lib)
if(GRIDSPH_MPI)
  target_link_libraries(gridsph_frame_write PRIVATE MPI::MPI_CXX)
  target_compile_definitions(gridsph_frame_write PRIVATE GRIDSPH_HAVE_MPI=1)
endif()
