#pragma once
// The processes a command runs on: a plain run (one process), or, started by mpirun with more
// than one rank, the MPI group of a decomposed run. Set up by main() before the commands run.
#include "model/run_group.hpp"

namespace gridsph::app {

// The group of this run: SingleProcess unless started by mpirun with more than one rank.
RunGroup& run_group();
// Called by main(): starts MPI when launched by mpirun (a build with MPI), else nothing.
void start_parallel(int& argc, char**& argv);
// A failure on one rank that the others cannot know of: stops all of them (MPI_Abort).
[[noreturn]] void abort_all(int code);
bool is_parallel();
// For the commands that run in one process (check, compare, view): under mpirun with more than
// one rank, N copies would write the same files, so they stop with std::invalid_argument (exit
// 2 on every rank, one message from the root).
void refuse_under_mpirun(const char* command);

}  // namespace gridsph::app
