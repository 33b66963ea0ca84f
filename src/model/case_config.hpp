#pragma once
// A case as read from a TOML case file, after validation, in the case's own frame (origin not
// yet applied) and in SI units. Filled by case/case_reader, turned into particles by
// case/particle_builder. Fixed-size arrays hold D = 1..3 components; only the first `dim` count.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/physics/scheme_kinds.hpp"
#include "model/measure_spec.hpp"

namespace gridsph {

using Vec3d = std::array<double, 3>;

struct Box {
  Vec3d min{0, 0, 0};
  Vec3d max{0, 0, 0};
};

// A tank: boundary particles in `layers` lattice layers around the inner box (open at the top,
// i.e. the +y side in 2D and +z side in 3D, when open_top). layers = 0 means ceil(2h/dx).
struct TankSpec {
  Box inner;
  int layers = 0;
  bool open_top = true;
};

// A [[geometry]] part: a closed triangle mesh (STL, OBJ, PLY) placed in the case frame by
// p' = R(scale p) + translate, R rotating about x, then y, then z (degrees). Filled on the
// lattice domain.min + (i + 0.5) dx (case/geometry_parts.hpp).
struct GeometrySpec {
  std::string name;            // for messages and `gridsph check`; default "geometry<i>"
  std::string file;            // as written in the case file
  std::string path;            // file, relative to the case file's folder when not absolute
  std::string role = "fluid";  // fluid: lattice points inside | wall: layers inside the solid | void: removes particles
  double scale = 1;
  Vec3d rotate{0, 0, 0};       // [degrees]
  Vec3d translate{0, 0, 0};    // [m]
  int layers = 0;              // walls: layers of dx on the solid side; 0: ceil(support/dx), as for the tank
};

struct ProbeSpec {
  std::string name;  // column "p_<name>" in gauges.csv
  Vec3d position{0, 0, 0};  // case frame [m]
};

struct GaugeSpec {
  double a = 0;                   // length scale of the dam break [m] (column width); 0: no Z/H/T
  double front_min_neighbours = 4;  // a fluid particle counts for the front with >= this many fluid neighbours within 2h
  double column_band = 0;         // h_column is measured over x in [wall_x, wall_x + band]; 0: 2*dx
  double column_wall_x = 0;       // x of the back wall, case frame [m]
  std::vector<ProbeSpec> probes;
};

struct PhysicsSpec {
  double rho0 = 1000.0;
  Vec3d gravity{0, -9.81, 0};  // default points down the last axis (set by the reader per dim)
  double c0_factor = 10.0;     // c0 = c0_factor * sqrt(|g| H_max)
  double c0 = 0;               // > 0 overrides c0_factor
  double h_max = 0;            // fluid height for c0; 0: the height of the fluid blocks
  double gamma = 7.0;
  double alpha = 1.0;
  double beta = 1.0;
  double phi_factor = 0.1;     // phi = phi_factor * h
  bool clamp_negative_pressure = true;
  double background_pressure = 0;  // [Pa], added to the EOS's pressure (flows without a free surface)
  bool wall_viscosity = false;  // artificial viscosity between fluid and wall particles (no-slip-like); off: free slip
  double wall_D = 0;           // 0: 5 |g| H_max (Monaghan 1994)
  double wall_r0_factor = 1.0; // r0 = wall_r0_factor * dx
  double rho_min = 0;          // a particle with a density outside [rho_min, rho_max] is removed;
  double rho_max = 0;          //   0: the defaults (see case_reader.cpp)
};

// The [scheme] table: which kernel, density scheme, diffusion, viscosity, integrator and time-step
// bound, after the preset was applied and the keys written explicitly overrode it.
struct SchemeSpec {
  std::string preset = "paper";  // paper | modern
  KernelKind kernel = KernelKind::cubic;
  DensityKind density = DensityKind::summation;
  DiffusionKind diffusion = DiffusionKind::none;
  double diffusion_delta = 0.1;
  ViscosityKind viscosity = ViscosityKind::artificial;
  double nu = 1e-6;  // [m^2/s]
  IntegratorKind integrator = IntegratorKind::leapfrog;
  int verlet_every = 40;
  TimeStepKind time_step = TimeStepKind::monaghan;
  WallKind walls = WallKind::repulsive;
  WallSlip wall_slip = WallSlip::free;
  ShiftingKind shifting = ShiftingKind::none;
  double shifting_coef = 2;
  double shifting_surface = 0.75;
};

struct TimeSpec {
  double t_end = 1.0;
  double courant = 0.2;
  double dt = 0;               // > 0: fixed time step
  double output_interval = 0.01;  // gauges every interval (exact times)
  int frame_every = 1;         // a particle frame every N-th output time; 0: no frames
  double checkpoint_interval = 0;  // > 0: also write a checkpoint every interval of simulated time
};

// [output]: how particle frames are written (io/vtk_writer.hpp, io/vtkhdf_writer.hpp).
struct OutputSpec {
  std::string format = "vtp";  // vtp: VTK XML PolyData, one file per process | hdf5: one VTKHDF file per frame
  // The point arrays of an hdf5 frame, in this order (vtp frames always hold all of them).
  std::vector<std::string> fields = {"velocity", "speed", "density", "pressure", "type", "id"};
  std::string position = "double";  // hdf5 Points: double | float | exact (double, plus the grid modes' cell and offset)
  int compression = 0;              // hdf5: deflate level 0-9 (0: none)
};
// Every field an hdf5 frame can hold.
inline const std::vector<std::string>& output_field_names() {
  static const std::vector<std::string> names = {"velocity", "speed", "density", "pressure", "type", "id"};
  return names;
}

struct RunSpec {
  std::string precision = "double";  // double | single | grid | gridf
  std::string backend = "cpu";       // cpu | cuda
  int threads = 0;                   // 0: OpenMP default
  double max_lost_fraction = 0.01;   // the run stops when more of the fluid particles have been removed
};

struct CaseConfig {
  std::string source;          // file the case came from (for messages), or "<builtin>"
  std::string name = "case";
  int dim = 2;
  Vec3d origin{0, 0, 0};       // translation of the whole case [m]
  Box domain;                  // a fluid particle leaving it is removed (the run stops past max_lost_fraction)
  // [domain] periodic: per axis, whether a particle leaving through one end re-enters at the
  // other (and the neighbours of one end include the other's particles)
  std::array<bool, 3> periodic{false, false, false};
  double dx = 0;
  double h_factor = 1.3;       // h = h_factor * dx
  std::vector<Box> fluid;
  std::optional<TankSpec> tank;
  std::vector<Box> walls;      // extra boundary blocks, filled with boundary particles
  std::vector<GeometrySpec> geometry;  // [[geometry]] mesh parts (3D only), after the boxes
  PhysicsSpec physics;
  SchemeSpec scheme;
  TimeSpec time;
  RunSpec run;
  OutputSpec output;
  GaugeSpec gauges;
  MeasureSpecs measures;  // [[measure.*]]
};

}  // namespace gridsph
