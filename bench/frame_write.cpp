// The time to write one particle frame of N particles, in each format: vtp (io/vtk_writer.hpp,
// one file per process) and hdf5 (io/vtkhdf_writer.hpp, one file written by all processes
// together), with and without deflate. Under mpirun each process writes N / ranks particles.
// A "raw" line writes the snapshot's own arrays (69 bytes a particle) with plain 4 MiB pwrites
// and no format at all: the speed this machine's page cache and disk give these bytes, the
// ceiling of any writer, measured in the same run. Prints seconds per frame, bytes per particle and GB/s of the files written (the slowest process
// counts; the page cache is flushed with fsync before the clock stops, so the figure is the
// disk's, comparable with `dd ... conv=fdatasync`).
//
// usage: gridsph_frame_write [N (10000000)] [REPEAT (3)] [DIR (.)] [ONLY: the kinds whose label holds it]
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/vtk_writer.hpp"
#include "io/vtkhdf_writer.hpp"
#include "model/case_config.hpp"

#ifdef GRIDSPH_HAVE_MPI
#include <mpi.h>
#endif

namespace fs = std::filesystem;
using gridsph::Snapshot;

namespace {

Snapshot particles(size_t n, unsigned seed) {
  Snapshot s;
  s.dim = 3;
  s.n_fluid = n;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  s.pos.resize(3 * n);
  s.vel.resize(3 * n);
  for (double& x : s.pos) x = u(rng);
  for (double& v : s.vel) v = u(rng) - 0.5;
  s.rho.resize(n);
  s.p.resize(n);
  for (size_t k = 0; k < n; ++k) s.rho[k] = 1000 + u(rng), s.p[k] = 1000 * u(rng);
  s.id.resize(n);
  for (size_t k = 0; k < n; ++k) s.id[k] = uint32_t(k + n * seed);
  s.type.assign(n, 0);
  return s;
}

// The snapshot's arrays as they lie in memory, one after the other, in 4 MiB pwrites.
void write_raw(const fs::path& p, const Snapshot& s) {
  const int fd = ::open(p.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
  if (fd < 0) throw std::runtime_error(p.string() + ": cannot create");
  off_t at = 0;
  auto put = [&](const void* data, size_t bytes) {
    const char* c = static_cast<const char*>(data);
    for (size_t k = 0; k < bytes; k += size_t(4) << 20) {
      const size_t m = std::min(bytes - k, size_t(4) << 20);
      if (::pwrite(fd, c + k, m, at) != ssize_t(m)) throw std::runtime_error(p.string() + ": write failed");
      at += off_t(m);
    }
  };
  put(s.pos.data(), 8 * s.pos.size());
  put(s.vel.data(), 8 * s.vel.size());
  put(s.rho.data(), 8 * s.rho.size());
  put(s.p.data(), 8 * s.p.size());
  put(s.id.data(), 4 * s.id.size());
  put(s.type.data(), s.type.size());
  ::close(fd);
}

void sync_file(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int rank = 0, ranks = 1;
  const void* comm = nullptr;
#ifdef GRIDSPH_HAVE_MPI
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  static MPI_Comm world = MPI_COMM_WORLD;
  if (ranks > 1) comm = &world;
#endif
  const size_t total = argc > 1 ? size_t(std::stod(argv[1])) : 10000000;
  const int repeat = argc > 2 ? std::stoi(argv[2]) : 3;
  const fs::path dir = argc > 3 ? fs::path(argv[3]) : fs::path(".");
  const std::string only = argc > 4 ? argv[4] : "";
  const size_t n = total / size_t(ranks) + (size_t(rank) < total % size_t(ranks) ? 1 : 0);
  const Snapshot s = particles(n, unsigned(rank + 1));
  auto barrier = [&] {
#ifdef GRIDSPH_HAVE_MPI
    MPI_Barrier(MPI_COMM_WORLD);
#endif
  };
  auto slowest = [&](double t) {
#ifdef GRIDSPH_HAVE_MPI
    MPI_Allreduce(MPI_IN_PLACE, &t, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
#endif
    return t;
  };
  auto total_bytes = [&](double b) {
#ifdef GRIDSPH_HAVE_MPI
    MPI_Allreduce(MPI_IN_PLACE, &b, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
#endif
    return b;
  };
  struct Kind {
    const char* label;
    bool hdf5;  // else vtp, or raw when fields holds "raw"
    int compression;
    std::vector<std::string> fields;
  };
  const std::vector<Kind> kinds = {
      {"raw (pwrite, 69 B/particle)", false, 0, {"raw"}},
      {"vtp (all fields)", false, 0, {}},
      {"hdf5 (all fields)", true, 0, gridsph::output_field_names()},
      {"hdf5 (all fields, deflate 1)", true, 1, gridsph::output_field_names()},
      {"hdf5 (density, id)", true, 0, {"density", "id"}},
  };
  if (rank == 0)
    std::printf("%zu particles on %d process(es), %d repeats, in %s\n%-30s %10s %10s %10s\n", total, ranks, repeat,
                dir.c_str(), "format", "s/frame", "B/particle", "GB/s");
  for (const Kind& k : kinds) {
    if (std::string(k.label).find(only) == std::string::npos) continue;
    std::vector<double> times;
    double bytes = 0;
    for (int r = 0; r < repeat; ++r) {
      const fs::path file = k.hdf5 ? dir / "bench_frame.hdf" : dir / ("bench_frame_p" + std::to_string(rank) + ".vtp");
      barrier();
      const auto t0 = std::chrono::steady_clock::now();
      if (k.hdf5) gridsph::write_vtkhdf(file.string(), s, {k.fields, "double", k.compression}, comm);
      else if (!k.fields.empty()) write_raw(file, s);
      else gridsph::write_vtp(file.string(), s);
      if (!k.hdf5 || rank == 0) sync_file(file);
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      times.push_back(slowest(t));
      bytes = total_bytes(!k.hdf5 || rank == 0 ? double(fs::file_size(file)) : 0.0);
      barrier();
      if (!k.hdf5 || rank == 0) fs::remove(file);
    }
    std::sort(times.begin(), times.end());
    const double med = times[times.size() / 2];
    if (rank == 0) std::printf("%-30s %10.3f %10.1f %10.3f\n", k.label, med, bytes / double(total), bytes / med / 1e9);
  }
#ifdef GRIDSPH_HAVE_MPI
  MPI_Finalize();
#endif
  return 0;
}
