#pragma once
// The few MPI calls gridsph makes, over one communicator: standard MPI-3 only (OpenMPI, MPICH or
// a cluster's MPI). Messages are bytes; sizes travel first.
#include <mpi.h>

#include <string>
#include <vector>

namespace gridsph::mpi {

// MPI_Init_thread (funneled: OpenMP threads, MPI from the main thread) and MPI_Finalize.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  // Whether this process was started by mpirun / srun / mpiexec (a launcher's environment).
  static bool launched();
};

class Comm {
 public:
  explicit Comm(MPI_Comm c = MPI_COMM_WORLD);
  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm raw() const { return c_; }
  const MPI_Comm* handle() const { return &c_; }  // for libraries that take the communicator (HDF5)

  bool any(bool mine) const;
  long long sum(long long mine) const;
  double min(double mine) const;
  void reduce(std::vector<double>& v, MPI_Op op) const;  // in place, everywhere
  void barrier() const;
  std::vector<std::string> gather(const std::string& mine) const;  // on rank 0
  std::vector<long long> allgather(long long mine) const;

  // Sends to `to_rank` and receives from `from_rank` (either may be MPI_PROC_NULL), sizes first.
  std::string sendrecv(const std::string& out, int to_rank, int from_rank, int tag) const;

 private:
  MPI_Comm c_;
  int rank_ = 0, size_ = 1;
};

// The rank of this process among those on its node (MPI_COMM_TYPE_SHARED): a GPU rank uses the
// device of that number, modulo the devices it has.
int local_rank(const Comm& c);

// Whether the MPI library says at run time that it accepts device pointers (Open MPI's
// MPIX_Query_cuda_support; false for an MPI without that extension). The GPU ranks stage their
// halos through pinned host memory either way: the device-pointer path is not written yet (it
// needs a CUDA-aware MPI and a GPU to be tested on), so run.json reports both facts.
bool cuda_aware_mpi();

}  // namespace gridsph::mpi
