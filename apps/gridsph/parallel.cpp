#include "parallel.hpp"

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#if GRIDSPH_HAVE_MPI
#include "mpi/mpi_comm.hpp"
#include "mpi/mpi_group.hpp"
#endif

namespace gridsph::app {

namespace {
SingleProcess g_single;
RunGroup* g_group = &g_single;
#if GRIDSPH_HAVE_MPI
std::unique_ptr<mpi::Session> g_session;
std::unique_ptr<mpi::Comm> g_comm;
std::unique_ptr<mpi::MpiGroup> g_mpi;
#endif
}  // namespace

RunGroup& run_group() { return *g_group; }
bool is_parallel() { return g_group->size() > 1; }

void start_parallel(int& argc, char**& argv) {
#if GRIDSPH_HAVE_MPI
  if (!mpi::Session::launched()) return;  // without mpirun everything behaves as a plain run
  g_session = std::make_unique<mpi::Session>(argc, argv);
  g_comm = std::make_unique<mpi::Comm>();
  if (g_comm->size() > 1) {
    g_mpi = std::make_unique<mpi::MpiGroup>(*g_comm);
    g_group = g_mpi.get();
  }
  // MPI_Finalize at exit, after every command's objects are gone.
  std::atexit([] {
    g_mpi.reset();
    g_comm.reset();
    g_session.reset();
  });
#else
  (void)argc;
  (void)argv;
#endif
}

void refuse_under_mpirun(const char* command) {
  if (!is_parallel()) return;
  throw std::invalid_argument(std::string("gridsph ") + command +
                              " runs in one process; under mpirun only `gridsph run` and `gridsph bench` are "
                              "decomposed");
}

void abort_all(int code) {
#if GRIDSPH_HAVE_MPI
  if (g_comm && g_comm->size() > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace gridsph::app
