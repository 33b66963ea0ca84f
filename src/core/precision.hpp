#pragma once
// Precision policies: the only place where the modes differ. Each policy names
//   Real  - the arithmetic type of the physics and the storage type of density, pressure, acceleration
//   Vel   - the storage and update type of velocity
//   Coord - the storage type of a position component (absolute coordinate, or offset from a cell corner)
// and provides
//   load/store       - position <-> structure-of-arrays storage
//   pair_vector      - r_i - r_j in the policy's own way, returned in Real
//   cell_of          - the search cell of a position
//   advance          - the position update x += dt v, re-basing cell and offset where needed
//   shift            - the periodic image: a position moved by a whole number of cells on one axis
//   to_double / from_double - absolute position in double, for input, output and gauges
// and one tuning figure, cpu_lanes: how many candidates the CPU's row loops evaluate per SIMD
// chunk (src/cpu/row_chunks.hpp; measured per mode, docs/performance.md).
// Physics code is written once against this interface (interaction.hpp, integrate.hpp).
#include <cmath>
#include <cstdint>

#include "grid_frame.hpp"
#include "hd.hpp"
#include "vec.hpp"

namespace gridsph {

// ---------------------------------------------------------------------------------------------
// Absolute coordinates stored in CoordT; the pair vector is a plain difference in CoordT.
// double: everything double. single: everything float (simulation time stays double elsewhere).
template <class CoordT, class RealT, class VelT>
struct AbsolutePolicy {
  using Real = RealT;
  using Vel = VelT;
  using Coord = CoordT;
  static constexpr bool cell_relative = false;

  template <int D>
  struct Pos {
    Vec<D, Coord> x;
  };

  template <int D>
  GRIDSPH_HD static Pos<D> load(Coord* const* x, const int32_t* const*, int i) {
    Pos<D> p;
    for (int d = 0; d < D; ++d) p.x[d] = x[d][i];
    return p;
  }
  template <int D>
  GRIDSPH_HD static void store(Coord* const* x, int32_t* const*, int i, const Pos<D>& p) {
    for (int d = 0; d < D; ++d) x[d][i] = p.x[d];
  }
  template <int D>
  GRIDSPH_HD static Vec<D, Real> pair_vector(const Pos<D>& a, const Pos<D>& b, const GridFrame<D>&) {
    Vec<D, Real> r;
    for (int d = 0; d < D; ++d) r[d] = Real(a.x[d] - b.x[d]);
    return r;
  }
  // The cell is found in double from the stored value, exactly as the value is, whatever CoordT.
  template <int D>
  GRIDSPH_HD static Vec<D, int32_t> cell_of(const Pos<D>& p, const GridFrame<D>& g) {
    Vec<D, int32_t> c;
    for (int d = 0; d < D; ++d) c[d] = int32_t(floor((double(p.x[d]) - g.origin[d]) * g.inv_cell_size));
    return c;
  }
  template <int D>
  GRIDSPH_HD static void advance(Pos<D>& p, const Vec<D, Vel>& v, double dt, const GridFrame<D>&) {
    const Coord cdt = Coord(dt);
    for (int d = 0; d < D; ++d) p.x[d] = p.x[d] + cdt * Coord(v[d]);
  }
  // The image `cells` cells away on axis d: x + cells * cell_size rounded once to Coord, then
  // stepped by one ulp at a time until its cell is the one `cells` away, so that rounding never
  // leaves an image outside its cell (an owner's halo layer and the image's cell must agree).
  // Host only: the exchange shifts packed particles on the host.
  template <int D>
  static void shift(Pos<D>& p, int d, int32_t cells, const GridFrame<D>& g) {
    auto cell = [&](Coord v) { return int32_t(floor((double(v) - g.origin[d]) * g.inv_cell_size)); };
    const int32_t want = cell(p.x[d]) + cells;
    Coord y = Coord(double(p.x[d]) + double(cells) * g.cell_size);
    while (cell(y) < want) y = std::nextafter(y, Coord(1e300));
    while (cell(y) > want) y = std::nextafter(y, Coord(-1e300));
    p.x[d] = y;
  }
  template <int D>
  GRIDSPH_HD static Vec<D, double> to_double(const Pos<D>& p, const GridFrame<D>&) {
    Vec<D, double> r;
    for (int d = 0; d < D; ++d) r[d] = double(p.x[d]);
    return r;
  }
  template <int D>
  GRIDSPH_HD static Pos<D> from_double(const Vec<D, double>& x, const GridFrame<D>&) {
    Pos<D> p;
    for (int d = 0; d < D; ++d) p.x[d] = Coord(x[d]);
    return p;
  }
};

// ---------------------------------------------------------------------------------------------
// The paper's computational grid (section 4): a position is the integer index of its search cell
// plus a float offset from that cell's lower corner, 0 <= offset < cell_size. The pair vector is
// (cell_i - cell_j) * cell_size + (offset_i - offset_j), evaluated in PairT: double for the
// paper's "partial double precision", float for the all-float variant.
template <class PairT, class VelT>
struct CellRelativePolicy {
  using Real = float;
  using Vel = VelT;
  using Coord = float;
  static constexpr bool cell_relative = true;

  template <int D>
  struct Pos {
    Vec<D, int32_t> c;
    Vec<D, float> o;
  };

  template <int D>
  GRIDSPH_HD static Pos<D> load(Coord* const* x, const int32_t* const* cell, int i) {
    Pos<D> p;
    for (int d = 0; d < D; ++d) {
      p.o[d] = x[d][i];
      p.c[d] = cell[d][i];
    }
    return p;
  }
  template <int D>
  GRIDSPH_HD static void store(Coord* const* x, int32_t* const* cell, int i, const Pos<D>& p) {
    for (int d = 0; d < D; ++d) {
      x[d][i] = p.o[d];
      cell[d][i] = p.c[d];
    }
  }
  template <int D>
  GRIDSPH_HD static Vec<D, Real> pair_vector(const Pos<D>& a, const Pos<D>& b, const GridFrame<D>& g) {
    Vec<D, Real> r;
    const PairT cs = PairT(g.cell_size);
    for (int d = 0; d < D; ++d)
      r[d] = Real(PairT(a.c[d] - b.c[d]) * cs + (PairT(a.o[d]) - PairT(b.o[d])));
    return r;
  }
  template <int D>
  GRIDSPH_HD static Vec<D, int32_t> cell_of(const Pos<D>& p, const GridFrame<D>&) {
    return p.c;
  }
  // Re-base one axis: `o` is a distance from the lower corner of cell `c`, in double. It moves to
  // the cell that holds it and only then is rounded to float; a value that rounds up onto the far
  // face moves on to the next cell, so 0 <= offset < cell_size always holds for the stored pair.
  template <int D>
  GRIDSPH_HD static void rebase(Pos<D>& p, int d, int32_t c, double o, const GridFrame<D>& g) {
    const double k = floor(o * g.inv_cell_size);
    o -= k * g.cell_size;
    c += int32_t(k);
    float of = float(o);
    if (of < 0.0f) of = 0.0f;
    if (double(of) >= g.cell_size) {
      of = 0.0f;
      c += 1;
    }
    p.c[d] = c;
    p.o[d] = of;
  }
  template <int D>
  GRIDSPH_HD static void advance(Pos<D>& p, const Vec<D, Vel>& v, double dt, const GridFrame<D>& g) {
    for (int d = 0; d < D; ++d) rebase<D>(p, d, p.c[d], double(p.o[d]) + dt * double(v[d]), g);
  }
  // The image `cells` cells away on axis d: the cell index moves, the offset stays. Exact.
  template <int D>
  static void shift(Pos<D>& p, int d, int32_t cells, const GridFrame<D>&) {
    p.c[d] += cells;
  }
  template <int D>
  GRIDSPH_HD static Vec<D, double> to_double(const Pos<D>& p, const GridFrame<D>& g) {
    Vec<D, double> r;
    for (int d = 0; d < D; ++d) r[d] = g.origin[d] + double(p.c[d]) * g.cell_size + double(p.o[d]);
    return r;
  }
  template <int D>
  GRIDSPH_HD static Pos<D> from_double(const Vec<D, double>& x, const GridFrame<D>& g) {
    Pos<D> p;
    for (int d = 0; d < D; ++d) rebase<D>(p, d, 0, x[d] - g.origin[d], g);
    return p;
  }
};

struct DoublePolicy : AbsolutePolicy<double, double, double> {
  static constexpr const char* name = "double";
  static constexpr int cpu_lanes = 8;
};
struct SinglePolicy : AbsolutePolicy<float, float, float> {
  static constexpr const char* name = "single";
  static constexpr int cpu_lanes = 8;
};
// The paper's method: cell + float offset, pair vector in double, velocity in double, rest float.
// grid's chunk width: 16 lanes where the compiler has AVX-512's 32 vector registers (the EPYC
// machines with AVX-512 measured 6.6 M against 5.9 M particle-steps/s with 8), 8 on AVX2 CPUs,
// where 16 lanes of a double pair vector are four 256-bit registers a value and GCC compiles a
// chunk as a loop of two halves with its constants spilled to the stack (Zen 3, dsph2d, 1
// thread: grid took 1.39x double's time with 16 lanes, 1.05x with 8). GRIDSPH_GRID_LANES=8|16
// on the compiler's command line overrides it, for measurements.
#ifndef GRIDSPH_GRID_LANES
#if defined(__AVX512F__)
#define GRIDSPH_GRID_LANES 16
#else
#define GRIDSPH_GRID_LANES 8
#endif
#endif
struct GridPolicy : CellRelativePolicy<double, double> {
  static constexpr const char* name = "grid";
  static constexpr int cpu_lanes = GRIDSPH_GRID_LANES;
};
// Beyond the paper: the same cell + float offset storage and double velocity, but the pair vector
// in float too, so the inner loop has no double arithmetic at all (for GPUs with slow FP64).
struct GridFloatPolicy : CellRelativePolicy<float, double> {
  static constexpr const char* name = "gridf";
  static constexpr int cpu_lanes = 8;
};

}  // namespace gridsph
