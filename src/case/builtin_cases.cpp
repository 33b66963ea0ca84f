#include "case/builtin_cases.hpp"

namespace gridsph {

// A verbatim copy of cases/dam_break_2d.toml (checked by tests/cli/case_reader_test.cpp).
const char* default_case_toml() {
  return R"GRIDSPH_CASE(# 2D dam break, the layout of Martin & Moyce (1952) as used in the paper.
# Length scale a = 0.05715 m (2.25 in): a water column a wide and 2a high stands at the left end
# of a tank 4a long and is released at t = 0. Coordinates are in metres, in the case frame; the
# vertical axis is the last one (y in 2D), gravity points down it.
#
# With dx = a/32 the case has 2048 fluid and 1362 boundary particles (3410 in all, the paper
# used about 2866); `gridsph check cases/dam_break_2d.toml` prints these counts.

[case]
name = "dam_break_2d"
dimension = 2          # 1, 2 or 3
origin = [0.0, 0.0]    # translation of the whole case; positions below are relative to it

[domain]
# A fluid particle leaving this box is removed and recorded in lost_particles.csv; the run stops
# only when more than run.max_lost_fraction of the fluid is lost. The tank's outer wall lies at
# x = -3dx .. 4a + 3dx and y >= -3dx; the box adds a few dx around it and reaches up to 10a (5a
# above the open top) so that the splash off the far wall stays inside.
min = [-0.012, -0.012]
max = [0.241, 0.5715]  # x: 4a + 12.4 mm, y: 10a (the jet up the far wall reaches 4a)

[resolution]
dx = 0.0017859375      # a/32, the initial particle spacing
h_factor = 1.3         # h = 1.3 dx, the smoothing length (kernel support 2h)

[[fluid]]
# The water column: a wide, 2a high, against the left wall. Particles sit at min + (i + 0.5) dx.
min = [0.0, 0.0]
max = [0.05715, 0.1143]   # [a, 2a]

[tank]
# Inner box of the tank, 4a long and 5a high (the run-up on the far wall stays inside), walled by boundary particles on the same lattice.
min = [0.0, 0.0]
max = [0.2286, 0.28575]   # [4a, 5a]
layers = 0             # boundary layers; 0: ceil(2h/dx) = 3, enough to fill a wall particle's support
open_top = true        # no lid

[physics]
rho0 = 1000.0          # reference density of water [kg/m^3]
gravity = [0.0, -9.81] # [m/s^2], down the vertical axis
c0_factor = 10.0       # c0 = 10 sqrt(g H), H the column height 2a: Mach ~ 0.1, density varies ~1 %
gamma = 7.0            # Tait equation exponent
alpha = 1.0            # artificial viscosity (linear term), as in the paper
beta = 1.0             # artificial viscosity (quadratic term), as in the paper
phi_factor = 0.1       # phi = 0.1 h, keeps the viscosity finite for close particles
clamp_negative_pressure = true   # no tension at the free surface
wall_viscosity = false          # free-slip walls: no artificial viscosity against wall particles
wall_D = 0.0           # boundary repulsion strength; 0: 5 g H (Monaghan 1994)
wall_r0_factor = 1.0   # boundary repulsion range r0 = dx

[time]
t_end = 0.45           # [s]; T = t sqrt(2g/a) reaches 8.3, well past the surge's impact on the far wall
courant = 0.2          # dt = 0.2 min(dt_force, dt_viscous)
dt = 0.0               # 0: adaptive time step
output_interval = 0.005   # gauges every 5 ms of simulated time
frame_every = 4        # a particle frame every 4th output time (every 20 ms)
checkpoint_interval = 0.0 # 0: no checkpoints

[run]
precision = "double"   # double | single | grid | gridf
backend = "cpu"        # cpu | cuda
threads = 0            # 0: the OpenMP default

[gauges]
a = 0.05715            # length scale for the dimensionless front Z = z/a, height H = h/(2a), time T
front_min_neighbours = 4   # a particle counts for the front with >= 4 fluid neighbours (no spray)
column_band = 0.0      # the column height is measured over x in [wall, wall + band]; 0: 2 dx
column_wall_x = 0.0    # x of the wall behind the column

[[gauges.probe]]
# Pressure at the foot of the far wall, where the surge hits: x = 4a - 1.5 dx, y = 1.5 dx.
name = "wall"          # column p_wall in gauges.csv
position = [0.22592109375, 0.00267890625]

[[measure.elevation]]
# The residual column as a wave gauge reads it (measure/column.csv): the free surface over
# x = dx, inside the column band of [gauges], where the kernel sum falls through 0.5. gauges.csv
# keeps the paper's h_column (the highest non-stray particle in the band, + dx/2), which compare
# and the paper's figures use.
name = "column"
at = [[0.0017859375]]
)GRIDSPH_CASE";
}

}  // namespace gridsph
