#include "mpi/decomposition_plan.hpp"

#include <algorithm>
#include <cmath>

namespace gridsph {

namespace {
int cell_on(const SolverSetup& s, double x, int axis) {
  const int c = int(std::floor((x - s.grid_origin[axis]) / s.cell_size));
  return std::clamp(c, 0, s.ncell[axis] - 1);
}

bool inside(const SolverSetup& w, const double* x, const int* lo, const int* hi) {
  for (int d = 0; d < w.dim; ++d) {
    const int c = cell_on(w, x[d], d);
    if (c < lo[d] || c > hi[d]) return false;
  }
  return true;
}

// The same, or one of its periodic images inside (a fixed particle whose image lies in a halo
// cell beyond the end of a periodic axis: the solver makes the image, HostParticles).
bool image_inside(const SolverSetup& w, const double* x, const int* lo, const int* hi) {
  for (int d = 0; d < w.dim; ++d) {
    const int c = cell_on(w, x[d], d), n = w.period[d];
    const auto in = [&](int k) { return k >= lo[d] && k <= hi[d]; };
    if (!(in(c) || (n && (in(c - n) || in(c + n))))) return false;
  }
  return true;
}
}  // namespace

void particle_slabs(const SolverSetup& whole, const std::vector<double>& pos, int stride, std::vector<double> slabs[3]) {
  const int dim = whole.dim;
  for (int a = 0; a < 3; ++a) slabs[a].assign(size_t(a < dim ? whole.ncell[a] : 1), 0.0);
  const size_t n = pos.size() / size_t(stride);
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < dim; ++a) slabs[a][size_t(cell_on(whole, pos[i * size_t(stride) + size_t(a)], a))] += 1;
}

int halo_cells(const SolverSetup& whole, int axis) {
  // mDBC: a wall particle's owner gathers the fluid around its ghost node x_b + 2 n_b, whose cell
  // lies up to ceil(2 |n_b,axis| / cell) cells from the wall's, and the gather reaches one more.
  if (whole.physics.walls != WallKind::mdbc || whole.boundary_normal.empty()) return 1;
  double reach = 0;
  for (size_t i = 0; i < whole.n_boundary(); ++i)
    reach = std::max(reach, 2 * std::abs(whole.boundary_normal[i * size_t(whole.dim) + size_t(axis)]));
  return 1 + int(std::ceil(reach / whole.cell_size));
}

Decomposition initial_decomposition(const SolverSetup& whole, int ranks) {
  std::vector<double> slabs[3];
  particle_slabs(whole, whole.fluid_pos, whole.dim, slabs);
  int halo[3] = {1, 1, 1};
  if (ranks > 1)  // one process: no neighbour but itself across a periodic wrap, whose images are its own walls
    for (int a = 0; a < whole.dim; ++a) halo[a] = halo_cells(whole, a);
  Decomposition dec = decompose(whole.dim, whole.ncell, slabs, ranks, halo);
  for (int a = 0; a < whole.dim; ++a) dec.period[a] = whole.period[a];
  return dec;
}

SolverSetup share_of(const SolverSetup& w, const Decomposition& dec, int rank) {
  const int D = w.dim;
  int own_lo[3], own_hi[3], held_lo[3], held_hi[3];
  dec.owned(rank, own_lo, own_hi);
  dec.held(rank, held_lo, held_hi);
  SolverSetup s;
  s.dim = D;
  s.physics = w.physics;
  s.cell_size = w.cell_size;
  s.threads = w.threads;
  s.n_fluid_total = w.n_fluid();
  for (int d = 0; d < 3; ++d) {
    s.grid_origin[d] = w.grid_origin[d];
    s.cell_lo[d] = d < D ? held_lo[d] : 0;
    s.ncell[d] = d < D ? held_hi[d] - held_lo[d] + 1 : 1;
    s.own_lo[d] = own_lo[d];
    s.own_hi[d] = own_hi[d];
    s.period[d] = w.period[d];
  }
  for (size_t i = 0; i < w.n_fluid(); ++i) {
    const double* x = &w.fluid_pos[i * size_t(D)];
    if (!inside(w, x, own_lo, own_hi)) continue;
    s.fluid_pos.insert(s.fluid_pos.end(), x, x + D);
    if (!w.fluid_vel.empty())
      s.fluid_vel.insert(s.fluid_vel.end(), &w.fluid_vel[i * size_t(D)], &w.fluid_vel[i * size_t(D)] + D);
    if (!w.fluid_rho.empty()) s.fluid_rho.push_back(w.fluid_rho[i]);  // continuity: the hydrostatic column
    s.fluid_id.push_back(w.fluid_id.empty() ? uint32_t(i) : w.fluid_id[i]);
  }
  for (size_t i = 0; i < w.n_boundary(); ++i) {
    const double* x = &w.boundary_pos[i * size_t(D)];
    if (!image_inside(w, x, held_lo, held_hi)) continue;
    s.boundary_pos.insert(s.boundary_pos.end(), x, x + D);
    if (!w.boundary_normal.empty())
      s.boundary_normal.insert(s.boundary_normal.end(), &w.boundary_normal[i * size_t(D)],
                               &w.boundary_normal[i * size_t(D)] + D);
    s.boundary_id.push_back(w.boundary_id.empty() ? uint32_t(w.n_fluid() + i) : w.boundary_id[i]);
  }
  return s;
}

std::vector<RankShare> plan_shares(const SolverSetup& w, const Decomposition& dec) {
  std::vector<RankShare> out(size_t(dec.ranks));
  for (int r = 0; r < dec.ranks; ++r) {
    RankShare& s = out[size_t(r)];
    s.rank = r;
    int held_lo[3], held_hi[3];
    dec.owned(r, s.own_lo, s.own_hi);
    dec.held(r, held_lo, held_hi);
    for (size_t i = 0; i < w.n_fluid(); ++i) {
      const double* x = &w.fluid_pos[i * size_t(w.dim)];
      if (inside(w, x, s.own_lo, s.own_hi))
        ++s.fluid;
      else if (image_inside(w, x, held_lo, held_hi))
        ++s.halo_fluid;
    }
    for (size_t i = 0; i < w.n_boundary(); ++i)
      if (image_inside(w, &w.boundary_pos[i * size_t(w.dim)], held_lo, held_hi)) ++s.boundary;
  }
  return out;
}

}  // namespace gridsph
