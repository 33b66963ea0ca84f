#pragma once
// What the three methods share in bench/geometry/sdf_compare: the lattice they classify (the
// case's lattice, origin + (i + 0.5) dx) and what each returns, so that the driver scores them
// all with the same analytic tests. Each library lives in its own file (sdf_cgal.cpp,
// sdf_openvdb.cpp), so their headers never meet.
#include <time.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace sdfbench {

using gridsph::geometry::P3;
using gridsph::geometry::TriangleMesh;

struct Grid {
  P3 origin{0, 0, 0};
  double dx = 1;
  int64_t n[3] = {0, 0, 0};
  size_t size() const { return size_t(n[0]) * size_t(n[1]) * size_t(n[2]); }
  size_t index(int64_t i, int64_t j, int64_t k) const { return (size_t(k) * size_t(n[1]) + size_t(j)) * size_t(n[0]) + size_t(i); }
  P3 point(int64_t i, int64_t j, int64_t k) const {
    return {origin[0] + (double(i) + 0.5) * dx, origin[1] + (double(j) + 0.5) * dx, origin[2] + (double(k) + 0.5) * dx};
  }
};

// Elapsed and process CPU seconds. The machine is shared with other builds: elapsed time with
// one thread is inflated by whatever else runs, CPU time much less so, and the ratio of the two
// says how many cores the run really got.
struct Span {
  double real = 0, cpu = 0;
};
class Stopwatch {
 public:
  Stopwatch() : real0_(real()), cpu0_(cpu()) {}
  Span lap() {
    const double r = real(), c = cpu();
    const Span s{r - real0_, c - cpu0_};
    real0_ = r, cpu0_ = c;
    return s;
  }

 private:
  static double real() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
  static double cpu() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
  }
  double real0_, cpu0_;
};

struct Result {
  Span build_time;   // the method's search structure (what a fill would build once)
  Span inside_time;  // classifying every lattice point
  Span layer_time;   // the wall layer: inside points within the thickness, with their vectors
  std::vector<uint8_t> inside;     // per lattice point (Grid::index): 1 inside
  std::vector<size_t> wall_index;  // wall points (Grid::index)
  std::vector<P3> wall_vec;        // per wall point: towards the nearest surface point, length the distance
  double own_bytes = -1;           // the structure's own size where the library reports it
  std::string open_report;         // what the method says about an open mesh
  std::string notes;
};

Result run_cgal(const TriangleMesh& m, const Grid& g, double thickness);
Result run_openvdb(const TriangleMesh& m, const Grid& g, double thickness);

}  // namespace sdfbench
