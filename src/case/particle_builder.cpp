#include "case/particle_builder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>

#include <fmt/format.h>

#include "case/case_limits.hpp"
#include "case/geometry_parts.hpp"
#include "case/input_error.hpp"
#include "core/grid_frame.hpp"
#include "core/kernel.hpp"
#include "core/physics/kernel_list.hpp"

namespace gridsph {

namespace {

using Points = std::vector<Vec3d>;

bool inside(const Vec3d& p, const Box& b, int dim) {  // half-open [min, max), like the fill rule
  for (int d = 0; d < dim; ++d)
    if (p[d] < b.min[d] || p[d] >= b.max[d]) return false;
  return true;
}

// Calls f(p) for every point lo + (i + 0.5) dx, i[d] = first[d] .. first[d] + n[d] - 1.
template <class F>
void for_lattice(int dim, const Vec3d& lo, double dx, const int64_t first[3], const int64_t n[3], F&& f) {
  int64_t m[3] = {1, 1, 1};
  for (int d = 0; d < dim; ++d) m[d] = n[d];
  for (int64_t k = 0; k < m[2]; ++k)
    for (int64_t j = 0; j < m[1]; ++j)
      for (int64_t i = 0; i < m[0]; ++i) {
        const int64_t idx[3] = {i, j, k};
        Vec3d p{0, 0, 0};
        for (int d = 0; d < dim; ++d) p[d] = lo[d] + (double(first[d] + idx[d]) + 0.5) * dx;
        f(p);
      }
}

// Lattice points of box b (anchored at b.min) that are not inside any of the boxes `skip`.
void fill_box(const Box& b, int dim, double dx, const std::vector<Box>& skip, Points& out) {
  int64_t first[3] = {0, 0, 0}, n[3] = {1, 1, 1};
  for (int d = 0; d < dim; ++d) n[d] = int64_t(lattice_count(b.min[d], b.max[d], dx));
  for_lattice(dim, b.min, dx, first, n, [&](const Vec3d& p) {
    for (const Box& s : skip)
      if (inside(p, s, dim)) return;
    out.push_back(p);
  });
}

// Tank walls: the inner box's lattice continued L layers outwards, minus the inner box (and
// minus everything at or above the inner top when the tank is open).
void fill_tank(const TankSpec& t, int L, int dim, double dx, Points& out) {
  int64_t first[3] = {0, 0, 0}, n[3] = {1, 1, 1};
  for (int d = 0; d < dim; ++d) {
    first[d] = -L;
    n[d] = int64_t(lattice_count(t.inner.min[d], -L, t.inner.max[d] + L * dx, dx));
  }
  const int top = dim - 1;
  for_lattice(dim, t.inner.min, dx, first, n, [&](const Vec3d& p) {
    if (inside(p, t.inner, dim)) return;
    if (t.open_top && p[top] >= t.inner.max[top]) return;
    out.push_back(p);
  });
}

// Drops fluid points closer than r to any boundary point (a hash grid of cell r keeps it linear).
Points remove_near(const Points& fluid, const Points& boundary, int dim, double r) {
  auto cell = [&](const Vec3d& p, int d) { return int64_t(std::floor(p[d] / r)); };
  auto key = [](int64_t a, int64_t b, int64_t c) {
    return uint64_t(a) * 0x9E3779B97F4A7C15ull ^ uint64_t(b) * 0xC2B2AE3D27D4EB4Full ^ uint64_t(c) * 0x165667B19E3779F9ull;
  };
  const int ry = dim > 1 ? 1 : 0, rz = dim > 2 ? 1 : 0;
  std::unordered_multimap<uint64_t, size_t> grid;
  // The cells next to a boundary point (its own and its neighbours): a fluid point in none of
  // them is far from every wall, and one lookup tells. Worth its 27 inserts per boundary point
  // where the fluid outnumbers the walls (10^7 points in a mesh case took 27 lookups each, 30 s,
  // without it), not in a small case with thick mesh walls. A key collision only sends a point
  // to the exact test.
  const bool prefilter = fluid.size() > 4 * boundary.size();
  std::unordered_set<uint64_t> near_cells;
  grid.reserve(boundary.size());
  if (prefilter) near_cells.reserve(boundary.size() * 4);
  for (size_t i = 0; i < boundary.size(); ++i) {
    const Vec3d& p = boundary[i];
    const int64_t c[3] = {cell(p, 0), dim > 1 ? cell(p, 1) : 0, dim > 2 ? cell(p, 2) : 0};
    grid.emplace(key(c[0], c[1], c[2]), i);
    if (prefilter)
      for (int dz = -rz; dz <= rz; ++dz)
        for (int dy = -ry; dy <= ry; ++dy)
          for (int dxi = -1; dxi <= 1; ++dxi) near_cells.insert(key(c[0] + dxi, c[1] + dy, c[2] + dz));
  }
  // A flag per point in parallel (the containers are only read), then the kept points in order:
  // the same result for any thread count.
  std::vector<uint8_t> near(fluid.size(), 0);
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < fluid.size(); ++k) {
    const Vec3d& p = fluid[k];
    const int64_t c[3] = {cell(p, 0), dim > 1 ? cell(p, 1) : 0, dim > 2 ? cell(p, 2) : 0};
    if (prefilter && !near_cells.count(key(c[0], c[1], c[2]))) continue;
    bool hit = false;
    for (int dz = -rz; dz <= rz && !hit; ++dz)
      for (int dy = -ry; dy <= ry && !hit; ++dy)
        for (int dxi = -1; dxi <= 1 && !hit; ++dxi) {
          auto range = grid.equal_range(key(c[0] + dxi, c[1] + dy, c[2] + dz));
          for (auto it = range.first; it != range.second && !hit; ++it) {
            const Vec3d& q = boundary[it->second];
            double r2 = 0;
            for (int d = 0; d < dim; ++d) r2 += (p[d] - q[d]) * (p[d] - q[d]);
            hit = r2 < r * r;
          }
        }
    near[k] = hit;
  }
  Points kept;
  kept.reserve(fluid.size());
  for (size_t k = 0; k < fluid.size(); ++k)
    if (!near[k]) kept.push_back(fluid[k]);
  return kept;
}

// mDBC's normals: the vector from a wall point to the nearest point of its wall's face. A tank
// point (outside the inner box) to the nearest point of the inner box: along the axis of its
// face, or at an edge or a corner to that edge or corner (the bisector on the diagonal). A point of
// a solid wall box to its nearest face (at equal distances, the sum: the bisector).
Vec3d tank_normal(const Vec3d& p, const Box& inner, int dim) {
  Vec3d n{0, 0, 0};
  for (int d = 0; d < dim; ++d) n[d] = std::clamp(p[d], inner.min[d], inner.max[d]) - p[d];
  return n;
}
// The faces across a periodic axis are no faces: the wall continues through the wrap.
Vec3d box_normal(const Vec3d& p, const Box& b, int dim, const std::array<bool, 3>& periodic) {
  double nearest = 1e300;
  for (int d = 0; d < dim; ++d)
    if (!periodic[size_t(d)]) nearest = std::min({nearest, p[d] - b.min[d], b.max[d] - p[d]});
  Vec3d n{0, 0, 0};
  const double tie = nearest * (1 + 1e-9) + 1e-15;
  for (int d = 0; d < dim; ++d) {
    if (periodic[size_t(d)]) continue;
    if (p[d] - b.min[d] <= tie) n[d] -= p[d] - b.min[d];
    if (b.max[d] - p[d] <= tie) n[d] += b.max[d] - p[d];
  }
  return n;
}

std::vector<double> flatten(const Points& pts, int dim, const Vec3d& origin) {
  std::vector<double> v;
  v.reserve(pts.size() * size_t(dim));
  for (const Vec3d& p : pts)
    for (int d = 0; d < dim; ++d) v.push_back(p[d] + origin[d]);
  return v;
}

// The kernel is made here, as before there was a choice of kernels: with -march=native the
// compiler contracts this sum into FMAs, and the contraction depends on the code around W.w; the
// paper's mass must stay bit-identical (SchemeCase.CaseWithoutSchemeBuildsAsBefore).
template <int D, template <int, class> class Kernel>
double lattice_sum_d(double dx, double h) {
  auto W = Kernel<D, double>::make(h);
  const int64_t K = int64_t(std::ceil(Kernel<D, double>::support_factor * h / dx)) + 1;
  int64_t lim[3] = {0, 0, 0};
  for (int d = 0; d < D; ++d) lim[d] = K;
  double s = 0;
  for (int64_t k = -lim[2]; k <= lim[2]; ++k)
    for (int64_t j = -lim[1]; j <= lim[1]; ++j)
      for (int64_t i = -lim[0]; i <= lim[0]; ++i) s += W.w(double(i * i + j * j + k * k) * dx * dx);
  return s;
}

// fn.template operator()<Kernel>() for the kernel type of `kind`: a lattice sum of that kernel.
template <class Fn>
double with_kernel_type(KernelKind kind, Fn&& fn) {
  switch (kind) {
#define GRIDSPH_KERNEL_CASE(key, Type) \
  case KernelKind::key: return fn.template operator()<Type>();
    GRIDSPH_FOR_EACH_KERNEL(GRIDSPH_KERNEL_CASE)
#undef GRIDSPH_KERNEL_CASE
  }
  return fn.template operator()<CubicSpline>();
}

template <int D>
double lattice_sum_kind(KernelKind kernel, double dx, double h) {
  return with_kernel_type(kernel, [&]<template <int, class> class K>() { return lattice_sum_d<D, K>(dx, h); });
}

// Sum over the lattice's neighbours k != 0 of F(r_k) r_k^4 / (r_k^2 + eta^2), F = (dW/dr) / r, the
// second moment of the laminar term as written (scheme_terms.hpp): -D / (V times it) is what makes
// the term exact for a quadratic velocity field on the lattice.
template <int D, template <int, class> class Kernel>
double lattice_moment_d(double dx, double h) {
  auto W = Kernel<D, double>::make(h);
  const int64_t K = int64_t(std::ceil(Kernel<D, double>::support_factor * h / dx)) + 1;
  int64_t lim[3] = {0, 0, 0};
  for (int d = 0; d < D; ++d) lim[d] = K;
  const double eta2 = 0.01 * h * h;
  double s = 0;
  for (int64_t k = -lim[2]; k <= lim[2]; ++k)
    for (int64_t j = -lim[1]; j <= lim[1]; ++j)
      for (int64_t i = -lim[0]; i <= lim[0]; ++i) {
        const double r2 = double(i * i + j * j + k * k) * dx * dx;
        if (r2 > 0) s += W.grad_factor(r2) * r2 * r2 / (r2 + eta2);
      }
  return s;
}

template <int D>
double lattice_moment_kind(KernelKind kernel, double dx, double h) {
  return with_kernel_type(kernel, [&]<template <int, class> class K>() { return lattice_moment_d<D, K>(dx, h); });
}

}  // namespace

double laminar_lattice_factor(int dim, double dx, double h, KernelKind kernel, double volume) {
  const double m = dim == 1   ? lattice_moment_kind<1>(kernel, dx, h)
                   : dim == 2 ? lattice_moment_kind<2>(kernel, dx, h)
                              : lattice_moment_kind<3>(kernel, dx, h);
  return -double(dim) / (volume * m);
}

double lattice_kernel_sum(int dim, double dx, double h, KernelKind kernel) {
  return dim == 1 ? lattice_sum_kind<1>(kernel, dx, h)
                  : dim == 2 ? lattice_sum_kind<2>(kernel, dx, h) : lattice_sum_kind<3>(kernel, dx, h);
}

double hydrostatic_density(const std::vector<Box>& fluid, int dim, const Vec3d& p, double rho0, double g, double B,
                           double gamma) {
  const int up = dim - 1;
  bool found = false;
  double top = 0;
  for (const Box& b : fluid) {
    bool over = true;  // b's horizontal extent contains p
    for (int d = 0; d < up; ++d) over = over && p[d] >= b.min[d] && p[d] <= b.max[d];
    if (over && (!found || b.max[up] > top)) top = b.max[up], found = true;
  }
  if (!found || !(g > 0) || !(B > 0)) return rho0;
  const double depth = top - p[up];
  return rho0 * std::pow(1 + rho0 * g * depth / B, 1 / gamma);
}

SolverSetup build_setup(const CaseConfig& c, std::vector<GeometryPartReport>* parts) {
  const int D = c.dim;
  const double dx = c.dx, h = c.h_factor * dx;
  SolverSetup s;
  s.dim = D;
  s.threads = c.run.threads;

  // Particles, in the case frame first.
  Points fluid, boundary;
  for (size_t i = 0; i < c.fluid.size(); ++i)
    fill_box(c.fluid[i], D, dx, std::vector<Box>(c.fluid.begin(), c.fluid.begin() + long(i)), fluid);
  Points normal;  // per boundary point (mDBC)
  if (c.tank) {
    fill_tank(*c.tank, tank_layers(c), D, dx, boundary);
    for (const Vec3d& q : boundary) normal.push_back(tank_normal(q, c.tank->inner, D));
  }
  for (size_t i = 0; i < c.walls.size(); ++i) {
    fill_box(c.walls[i], D, dx, std::vector<Box>(c.walls.begin(), c.walls.begin() + long(i)), boundary);
    for (size_t k = normal.size(); k < boundary.size(); ++k) normal.push_back(box_normal(boundary[k], c.walls[i], D, c.periodic));
  }
  // The mesh parts after the boxes; a case without them is built exactly as before.
  std::vector<Box> columns = c.fluid;  // the hydrostatic columns: boxes and the mesh fluid's extents
  if (!c.geometry.empty()) {
    GeometryParticles g = add_geometry_parts(c, fluid, boundary, normal);
    columns.insert(columns.end(), g.fluid_columns.begin(), g.fluid_columns.end());
    if (parts) *parts = std::move(g.parts);
  }
  // A fluid box that overlaps a [[wall]] box (an obstacle standing in the water column) is
  // clipped by it: no fluid inside the wall's solid (by the fill rule), where the fluid's lattice,
  // offset by dx/2 from the wall's, would sit between its particles (more than dx/2 from each).
  fluid.erase(std::remove_if(fluid.begin(), fluid.end(),
                             [&](const Vec3d& p) {
                               return std::any_of(c.walls.begin(), c.walls.end(),
                                                  [&](const Box& w) { return inside(p, w, D); });
                             }),
              fluid.end());
  fluid = remove_near(fluid, boundary, D, 0.5 * dx);
  if (fluid.empty())
    throw InputError(c.source, 0, "fluid", "", "no fluid particle is left (every one lies within dx/2 of a wall)");
  s.fluid_pos = flatten(fluid, D, c.origin);
  s.boundary_pos = flatten(boundary, D, c.origin);
  s.boundary_normal = flatten(normal, D, Vec3d{0, 0, 0});

  // Cell grid over the domain, in absolute coordinates.
  // The kernel's support (2h, or 3h for the quintic) with the margin.
  // A periodic axis widens it to a whole number of cells along that axis (case_limits.cpp).
  s.cell_size = search_cell_size(c);
  for (int d = 0; d < D; ++d) {
    s.grid_origin[d] = c.domain.min[d] + c.origin[d];
    s.ncell[d] = search_cells_on(c, d, s.cell_size);
    s.period[d] = c.periodic[size_t(d)] ? s.ncell[d] : 0;
  }

  // Constants.
  const PhysicsSpec& ph = c.physics;
  PhysicsParams& p = s.physics;
  p.dx = dx;
  p.h = h;
  p.rho0 = ph.rho0;
  // Summation density: the mass that gives rho0 on the full lattice; continuity density
  // (integrated from the initial fluid_rho): rho0 times the particle's volume dx^D.
  if (c.scheme.density == DensityKind::continuity)
    p.mass = ph.rho0 * std::pow(dx, D);
  else
    p.mass = ph.rho0 / lattice_kernel_sum(D, dx, h, c.scheme.kernel);
  double hmax = ph.h_max;
  if (hmax <= 0) {  // height of the fluid blocks (and mesh parts) along the vertical (last) axis
    double lo = columns[0].min[size_t(D - 1)], hi = columns[0].max[size_t(D - 1)];
    for (const Box& b : columns) lo = std::min(lo, b.min[size_t(D - 1)]), hi = std::max(hi, b.max[size_t(D - 1)]);
    hmax = hi - lo;
  }
  double g = 0;
  for (int d = 0; d < 3; ++d) p.gravity[d] = d < D ? ph.gravity[d] : 0, g += p.gravity[d] * p.gravity[d];
  g = std::sqrt(g);
  p.c0 = ph.c0 > 0 ? ph.c0 : ph.c0_factor * std::sqrt(g * hmax);
  if (!(p.c0 > 0))
    throw InputError(c.source, 0, "physics.c0", fmt::format("{}", ph.c0),
                     "without gravity the sound speed cannot follow from c0_factor * sqrt(g H); set physics.c0 > 0");
  p.gamma = ph.gamma;
  p.B = p.c0 * p.c0 * ph.rho0 / ph.gamma;
  p.alpha = ph.alpha;
  p.beta = ph.beta;
  p.phi = ph.phi_factor * h;
  // Monaghan (1994): D of the order of the largest velocity squared, 5 g H. Without gravity
  // there is no such scale; 0.1 c0^2 is the same order (with c0 = 10 sqrt(gH), 5gH = 0.05 c0^2).
  p.wall_D = ph.wall_D > 0 ? ph.wall_D : 5 * g * hmax;
  if (!(p.wall_D > 0)) p.wall_D = 0.1 * p.c0 * p.c0;
  p.wall_r0 = ph.wall_r0_factor * dx;
  p.clamp_negative_pressure = ph.clamp_negative_pressure;
  p.p_background = ph.background_pressure;
  p.wall_viscosity = ph.wall_viscosity;
  p.courant = c.time.courant;
  p.rho_min = ph.rho_min;
  p.rho_max = ph.rho_max;
  // The scheme.
  const SchemeSpec& sc = c.scheme;
  p.kernel = sc.kernel;
  p.density = sc.density;
  p.diffusion = sc.diffusion;
  p.diffusion_delta = sc.diffusion_delta;
  p.viscosity = sc.viscosity;
  p.nu = sc.nu;
  if (sc.viscosity == ViscosityKind::laminar)
    p.laminar_lattice = laminar_lattice_factor(D, dx, h, sc.kernel, p.mass / ph.rho0);
  p.integrator = sc.integrator;
  p.verlet_every = sc.verlet_every;
  p.time_step = sc.time_step;
  p.walls = sc.walls;
  p.wall_slip = sc.wall_slip;
  p.shifting = sc.shifting;
  p.shifting_coef = sc.shifting_coef;
  p.shifting_surface = sc.shifting_surface;
  // A continuity density starts from the hydrostatic column (a summation density is computed
  // from the positions: fluid_rho stays empty, rho0).
  if (sc.density == DensityKind::continuity) {
    s.fluid_rho.reserve(fluid.size());
    for (const Vec3d& q : fluid) s.fluid_rho.push_back(hydrostatic_density(columns, D, q, ph.rho0, g, p.B, ph.gamma));
  }
  return s;
}

CaseSummary summarize(const CaseConfig& c, const SolverSetup& s, double bytes_per_particle) {
  CaseSummary r;
  r.n_fluid = s.n_fluid();
  r.n_boundary = s.n_boundary();
  r.h = s.physics.h;
  r.c0 = s.physics.c0;
  r.B = s.physics.B;
  r.mass = s.physics.mass;
  r.dt_estimate = c.time.dt > 0 ? c.time.dt : c.time.courant * r.h / (r.c0 * (1 + 0.6 * s.physics.alpha));
  r.steps_estimate = std::ceil(c.time.t_end / r.dt_estimate) + std::floor(c.time.t_end / c.time.output_interval);
  r.memory_bytes = double(r.n_fluid + r.n_boundary) * bytes_per_particle;
  return r;
}

}  // namespace gridsph
