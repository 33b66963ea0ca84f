#include "mpi/mpi_comm.hpp"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#if __has_include(<mpi-ext.h>)
#include <mpi-ext.h>  // Open MPI's extensions: MPIX_CUDA_AWARE_SUPPORT, MPIX_Query_cuda_support
#endif

namespace gridsph::mpi {

namespace {
void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI error in ") + what);
}
}  // namespace

Session::Session(int& argc, char**& argv) {
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
}
Session::~Session() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}
bool Session::launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS", "MV2_COMM_WORLD_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

Comm::Comm(MPI_Comm c) : c_(c) {
  MPI_Comm_rank(c_, &rank_);
  MPI_Comm_size(c_, &size_);
}

bool Comm::any(bool mine) const {
  int in = mine ? 1 : 0, out = 0;
  check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, c_), "MPI_Allreduce");
  return out != 0;
}
long long Comm::sum(long long mine) const {
  long long out = 0;
  check(MPI_Allreduce(&mine, &out, 1, MPI_LONG_LONG, MPI_SUM, c_), "MPI_Allreduce");
  return out;
}
double Comm::min(double mine) const {
  double out = 0;
  check(MPI_Allreduce(&mine, &out, 1, MPI_DOUBLE, MPI_MIN, c_), "MPI_Allreduce");
  return out;
}
void Comm::reduce(std::vector<double>& v, MPI_Op op) const {
  if (v.empty()) return;
  check(MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_DOUBLE, op, c_), "MPI_Allreduce");
}
void Comm::barrier() const { check(MPI_Barrier(c_), "MPI_Barrier"); }

std::vector<std::string> Comm::gather(const std::string& mine) const {
  const long long n = (long long)mine.size();
  std::vector<long long> sizes(rank_ == 0 ? size_t(size_) : 0);
  check(MPI_Gather(&n, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, 0, c_), "MPI_Gather");
  std::vector<int> counts, displs;
  std::string all;
  if (rank_ == 0) {
    long long total = 0;
    for (long long s : sizes) {
      counts.push_back(int(s));
      displs.push_back(int(total));
      total += s;
    }
    if (total > (long long)INT32_MAX) throw std::runtime_error("MPI gather of more than 2 GB");
    all.resize(size_t(total));
  }
  check(MPI_Gatherv(mine.data(), int(n), MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, 0, c_),
        "MPI_Gatherv");
  std::vector<std::string> out;
  if (rank_ == 0)
    for (int r = 0; r < size_; ++r) out.push_back(all.substr(size_t(displs[size_t(r)]), size_t(counts[size_t(r)])));
  return out;
}

std::vector<long long> Comm::allgather(long long mine) const {
  std::vector<long long> out(static_cast<size_t>(size_));
  check(MPI_Allgather(&mine, 1, MPI_LONG_LONG, out.data(), 1, MPI_LONG_LONG, c_), "MPI_Allgather");
  return out;
}

std::string Comm::sendrecv(const std::string& out, int to_rank, int from_rank, int tag) const {
  long long n_out = (long long)out.size(), n_in = 0;
  check(MPI_Sendrecv(&n_out, 1, MPI_LONG_LONG, to_rank, tag, &n_in, 1, MPI_LONG_LONG, from_rank, tag, c_,
                     MPI_STATUS_IGNORE),
        "MPI_Sendrecv");
  if (from_rank == MPI_PROC_NULL) n_in = 0;
  std::string in(size_t(n_in), '\0');
  check(MPI_Sendrecv(out.data(), int(n_out), MPI_BYTE, to_rank, tag + 1, in.data(), int(n_in), MPI_BYTE, from_rank,
                     tag + 1, c_, MPI_STATUS_IGNORE),
        "MPI_Sendrecv");
  return in;
}

int local_rank(const Comm& c) {
  MPI_Comm node;
  MPI_Comm_split_type(c.raw(), MPI_COMM_TYPE_SHARED, c.rank(), MPI_INFO_NULL, &node);
  int r = 0;
  MPI_Comm_rank(node, &r);
  MPI_Comm_free(&node);
  return r;
}

bool cuda_aware_mpi() {
#if defined(MPIX_CUDA_AWARE_SUPPORT) && MPIX_CUDA_AWARE_SUPPORT
  return MPIX_Query_cuda_support() == 1;
#else
  return false;  // built without the extension, or Debian's Open MPI (built without CUDA)
#endif
}

}  // namespace gridsph::mpi
