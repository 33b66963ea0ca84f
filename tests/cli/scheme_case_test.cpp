// The case file's [scheme] table (case/scheme_keys.cpp): presets, explicit keys over the preset,
// the modern preset's viscosity defaults, every error naming key and value, --set, the writer's
// round trip, the README's generated table, and what build_setup and the gauges make of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include "case/case_geometry.hpp"
#include "case/case_limits.hpp"
#include "case/case_reader.hpp"
#include "case/case_schema.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "case/scheme_keys.hpp"
#include "core/grid_frame.hpp"
#include "core/kernel.hpp"
#include "core/physics/kernel_list.hpp"
#include "measure/gauges.hpp"
#include "model/snapshot.hpp"
#include "support/gauges_reference.hpp"
#include "support/source_files.hpp"

using gridsph::testing::source_file;

namespace gridsph {
namespace {

// A small valid 2D case (a column 0.4 x 0.3 in a tank); line 1 is "[case]", [scheme] is appended.
const std::string kBase =
    "[case]\n"
    "dimension = 2\n"
    "[domain]\n"
    "min = [-0.5, -0.5]\n"
    "max = [1.5, 1.5]\n"
    "[resolution]\n"
    "dx = 0.1\n"
    "[[fluid]]\n"
    "min = [0.0, 0.0]\n"
    "max = [0.4, 0.3]\n"
    "[tank]\n"
    "min = [0.0, 0.0]\n"
    "max = [0.6, 0.5]\n"
    "layers = 1\n";  // 14 lines

CaseConfig read(const std::string& scheme, const std::vector<std::string>& sets = {}, std::string base = kBase) {
  return read_case_string(base + scheme, "t.toml", sets);
}

void expect_same(const SchemeSpec& a, const SchemeSpec& b) {
  EXPECT_EQ(a.preset, b.preset);
  EXPECT_EQ(a.kernel, b.kernel);
  EXPECT_EQ(a.density, b.density);
  EXPECT_EQ(a.diffusion, b.diffusion);
  EXPECT_EQ(a.diffusion_delta, b.diffusion_delta);
  EXPECT_EQ(a.viscosity, b.viscosity);
  EXPECT_EQ(a.nu, b.nu);
  EXPECT_EQ(a.integrator, b.integrator);
  EXPECT_EQ(a.verlet_every, b.verlet_every);
  EXPECT_EQ(a.time_step, b.time_step);
  EXPECT_EQ(a.walls, b.walls);
  EXPECT_EQ(a.wall_slip, b.wall_slip);
}

// Reads base + scheme, expects an InputError naming `key` whose text contains every part.
InputError expect_error(const std::string& scheme, const std::string& key, const std::vector<std::string>& parts,
                        const std::vector<std::string>& sets = {}, std::string base = kBase) {
  try {
    build_setup(read(scheme, sets, base));
  } catch (const InputError& e) {
    EXPECT_EQ(e.key, key) << e.what();
    EXPECT_EQ(e.file, "t.toml");
    const std::string w = e.what();
    for (const auto& p : parts) EXPECT_NE(w.find(p), std::string::npos) << "'" << p << "' not in: " << w;
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << scheme;
  return InputError("", 0, "", "", "");
}

TEST(SchemeCase, PresetsResolve) {
  expect_same(scheme_preset("paper"), SchemeSpec{});  // the struct's defaults are the paper's
  const SchemeSpec m = scheme_preset("modern");
  EXPECT_EQ(m.preset, "modern");
  EXPECT_EQ(m.kernel, KernelKind::wendland_c2);
  EXPECT_EQ(m.density, DensityKind::continuity);
  EXPECT_EQ(m.diffusion, DiffusionKind::fourtakas);
  EXPECT_EQ(m.diffusion_delta, 0.1);
  EXPECT_EQ(m.viscosity, ViscosityKind::artificial);
  EXPECT_EQ(m.nu, 1e-6);
  EXPECT_EQ(m.integrator, IntegratorKind::symplectic);
  EXPECT_EQ(m.verlet_every, 40);
  EXPECT_EQ(m.time_step, TimeStepKind::dualsphysics);
  EXPECT_TRUE(is_paper_scheme(scheme_preset("paper")));
  EXPECT_FALSE(is_paper_scheme(m));

  expect_same(read("").scheme, SchemeSpec{});
  expect_same(read("[scheme]\n").scheme, SchemeSpec{});
  expect_same(read("[scheme]\npreset = \"modern\"\n").scheme, m);
}

TEST(SchemeCase, ExplicitKeyOverridesPreset) {
  const SchemeSpec s = read("[scheme]\npreset = \"modern\"\nkernel = \"quintic\"\ndiffusion = \"molteni\"\n"
                            "diffusion_delta = 0.2\nviscosity = \"laminar\"\nnu = 1e-5\n").scheme;
  EXPECT_EQ(s.preset, "modern");
  EXPECT_EQ(s.kernel, KernelKind::quintic);
  EXPECT_EQ(s.density, DensityKind::continuity);  // the preset's
  EXPECT_EQ(s.diffusion, DiffusionKind::molteni);
  EXPECT_EQ(s.diffusion_delta, 0.2);
  EXPECT_EQ(s.viscosity, ViscosityKind::laminar);
  EXPECT_EQ(s.nu, 1e-5);
  EXPECT_EQ(s.integrator, IntegratorKind::symplectic);  // the preset's
  const SchemeSpec p = read("[scheme]\nintegrator = \"symplectic\"\nverlet_every = 7\n").scheme;
  EXPECT_EQ(p.preset, "paper");
  EXPECT_EQ(p.kernel, KernelKind::cubic);
  EXPECT_EQ(p.integrator, IntegratorKind::symplectic);
  EXPECT_EQ(p.verlet_every, 7);
}

TEST(SchemeCase, ModernSetsViscosityDefaultsUnlessPhysicsSetsThem) {
  CaseConfig paper = read("");
  EXPECT_EQ(paper.physics.alpha, 1.0);
  EXPECT_EQ(paper.physics.beta, 1.0);
  CaseConfig m = read("[scheme]\npreset = \"modern\"\n");
  EXPECT_EQ(m.physics.alpha, 0.01);
  EXPECT_EQ(m.physics.beta, 0.0);
  CaseConfig a = read("[physics]\nalpha = 0.5\n[scheme]\npreset = \"modern\"\n");
  EXPECT_EQ(a.physics.alpha, 0.5);
  EXPECT_EQ(a.physics.beta, 0.0);
  CaseConfig b = read("[physics]\nbeta = 2\n", {"scheme.preset=modern"});
  EXPECT_EQ(b.physics.alpha, 0.01);
  EXPECT_EQ(b.physics.beta, 2.0);
  EXPECT_EQ(build_setup(m).physics.alpha, 0.01);
  EXPECT_EQ(build_setup(m).physics.beta, 0.0);
}

TEST(SchemeCase, UnknownValuesSuggestTheClosest) {
  InputError e = expect_error("[scheme]\nkernel = \"wendland_c3\"\n", "scheme.kernel",
                              {"t.toml:16", "\"wendland_c3\"", "cubic", "quintic", "did you mean"});
  EXPECT_EQ(e.value, "\"wendland_c3\"");
  EXPECT_EQ(e.line, 16);
  expect_error("[scheme]\npreset = \"modrn\"\n", "scheme.preset", {"\"modrn\"", "did you mean \"modern\""});
  expect_error("[scheme]\ndensity = \"sumation\"\n", "scheme.density", {"did you mean \"summation\""});
  expect_error("[scheme]\nintegrator = \"euler\"\n", "scheme.integrator", {"\"euler\"", "leapfrog"});
  expect_error("[scheme]\ntime_step = 3\n", "scheme.time_step", {"must be a string", "\"monaghan\""});
  expect_error("[scheme]\nkernal = \"cubic\"\n", "scheme.kernal", {"did you mean 'scheme.kernel'"});
}

TEST(SchemeCase, DiffusionNeedsContinuity) {
  InputError e = expect_error("[scheme]\ndiffusion = \"molteni\"\n", "scheme.diffusion",
                              {"\"molteni\"", "scheme.density", "\"summation\"", "\"continuity\""});
  EXPECT_EQ(e.line, 16);
  // The modern preset's diffusion with the summation density written explicitly: at the density.
  expect_error("[scheme]\npreset = \"modern\"\ndensity = \"summation\"\n", "scheme.density",
               {"\"summation\"", "scheme.diffusion", "\"fourtakas\""});
  EXPECT_NO_THROW(read("[scheme]\npreset = \"modern\"\ndensity = \"summation\"\ndiffusion = \"none\"\n"));
}

TEST(SchemeCase, ParametersOutOfRange) {
  expect_error("[scheme]\ndiffusion_delta = 0\n", "scheme.diffusion_delta", {"= 0", "must be in (0, 1]"});
  expect_error("[scheme]\ndiffusion_delta = 1.5\n", "scheme.diffusion_delta", {"= 1.5", "(0, 1]"});
  EXPECT_EQ(read("[scheme]\ndiffusion_delta = 1\n").scheme.diffusion_delta, 1.0);
  expect_error("[scheme]\nnu = 0\n", "scheme.nu", {"= 0", "must be > 0"});
  expect_error("[scheme]\nnu = -1e-6\n", "scheme.nu", {"-1e-06", "must be > 0"});
  expect_error("[scheme]\nverlet_every = 0\n", "scheme.verlet_every", {"= 0", ">= 1"});
  expect_error("[scheme]\nverlet_every = 2.5\n", "scheme.verlet_every", {"2.5", "must be an integer"});
  // what is not built says so, naming the keys
  EXPECT_NO_THROW(read("[scheme]\npreset = \"modern\"\nintegrator = \"verlet\"\n"));
  EXPECT_NO_THROW(read("[scheme]\npreset = \"modern\"\nintegrator = \"leapfrog\"\n"));
  expect_error("[scheme]\nnu = \"x\"\n", "scheme.nu", {"must be a number"});
}

TEST(SchemeCase, EverySchemeIsAcceptedOnEitherBackend) {
  EXPECT_NO_THROW(read("[scheme]\npreset = \"modern\"\n[run]\nbackend = \"cuda\"\n"));
  EXPECT_NO_THROW(read("[scheme]\nkernel = \"quintic\"\n", {"run.backend=cuda"}));
  EXPECT_NO_THROW(read("[scheme]\nnu = 2e-6\nverlet_every = 3\n[run]\nbackend = \"cuda\"\n"));
}

TEST(SchemeCase, SetOverrides) {
  const SchemeSpec s = read("", {"scheme.preset=modern", "scheme.kernel=quintic", "scheme.nu=2e-6",
                                 "scheme.verlet_every=5", "scheme.diffusion=\"molteni\""})
                           .scheme;
  EXPECT_EQ(s.preset, "modern");
  EXPECT_EQ(s.kernel, KernelKind::quintic);
  EXPECT_EQ(s.nu, 2e-6);
  EXPECT_EQ(s.verlet_every, 5);
  EXPECT_EQ(s.diffusion, DiffusionKind::molteni);
  EXPECT_EQ(read("[scheme]\npreset = \"modern\"\n", {"scheme.preset=paper"}).scheme.kernel, KernelKind::cubic);
  InputError e = expect_error("", "scheme.kernel", {"(from --set)", "did you mean \"quintic\""}, {"scheme.kernel=quintc"});
  EXPECT_EQ(e.line, 0);
  expect_error("", "scheme.kernl", {"--set: unknown key", "did you mean 'scheme.kernel'"}, {"scheme.kernl=cubic"});
}

TEST(SchemeCase, WriterRoundTrip) {
  const std::vector<std::string> schemes = {
      "",
      "[scheme]\npreset = \"modern\"\n",
      "[scheme]\npreset = \"modern\"\nkernel = \"wendland_c4\"\ndiffusion = \"molteni\"\ndiffusion_delta = "
      "0.123456789012345678\nviscosity = \"laminar\"\nnu = 8.9e-7\n",
      "[scheme]\nkernel = \"quintic\"\nintegrator = \"symplectic\"\nverlet_every = 17\ntime_step = \"dualsphysics\"\n",
  };
  for (const auto& sch : schemes) {
    const CaseConfig a = read(sch);
    const std::string text = write_case_toml(a);
    EXPECT_NE(text.find("\n[scheme]\npreset = "), std::string::npos) << text;
    const CaseConfig b = read_case_string(text, "rt.toml");
    expect_same(a.scheme, b.scheme);
    EXPECT_EQ(a.physics.alpha, b.physics.alpha);
    EXPECT_EQ(a.physics.beta, b.physics.beta);
    EXPECT_EQ(text, write_case_toml(b));
  }
}

TEST(SchemeCase, SchemaKeysComeFromTheDescriptor) {
  const SchemaSection* s = find_section("scheme");
  ASSERT_NE(s, nullptr);
  const std::vector<const char*> keys = scheme_key_table().schema_keys();
  ASSERT_EQ(s->keys.size(), keys.size());
  for (size_t i = 0; i < keys.size(); ++i) EXPECT_STREQ(s->keys[i], keys[i]);
  EXPECT_STREQ(s->keys[0], "preset");
  EXPECT_EQ(keys.size(), 15u);
}

TEST(SchemeCase, ReadmeHasTheGeneratedTable) {
  std::ifstream in(source_file("README.md"), std::ios::binary);
  ASSERT_TRUE(in);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  const std::string begin = "<!-- scheme keys: generated by scheme_keys_markdown(), checked by SchemeCase.ReadmeHasTheGeneratedTable -->\n";
  const std::string end = "<!-- end of scheme keys -->";
  const size_t b = readme.find(begin), e = readme.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(readme.substr(b + begin.size(), e - b - begin.size()), scheme_keys_markdown())
      << "paste this table into README.md:\n"
      << scheme_keys_markdown();
}

// --- build_setup ---

double cubic_lattice_sum_2d(double dx, double h) {  // the formula build_setup used before [scheme]
  auto W = CubicSpline<2, double>::make(h);
  const int64_t K = int64_t(std::ceil(2 * h / dx)) + 1;
  double s = 0;
  for (int64_t j = -K; j <= K; ++j)
    for (int64_t i = -K; i <= K; ++i) s += W.w(double(i * i + j * j) * dx * dx);
  return s;
}

TEST(SchemeCase, CaseWithoutSchemeBuildsAsBefore) {
  const CaseConfig c = read("");
  const SolverSetup s = build_setup(c);
  const double h = 1.3 * 0.1;
  EXPECT_EQ(s.cell_size, 2 * h * (1 + kCellMargin));
  EXPECT_EQ(s.physics.mass, 1000.0 / cubic_lattice_sum_2d(0.1, h));
  EXPECT_EQ(lattice_kernel_sum(2, 0.1, h), cubic_lattice_sum_2d(0.1, h));
  EXPECT_TRUE(s.fluid_rho.empty());
  EXPECT_TRUE(s.physics.paper_scheme());
  CaseConfig c0 = c;
  c0.tank->layers = 0;
  EXPECT_EQ(tank_layers(c0), 3);  // ceil(2 * 1.3)
  double per_axis[3];
  search_cell_count(c, per_axis);
  EXPECT_EQ(per_axis[0], std::ceil(2.0 / (2.0 * 1.3 * 0.1 * (1 + kCellMargin))));
  // [scheme] written with the paper's values builds the identical setup.
  const SolverSetup t = build_setup(read("[scheme]\npreset = \"paper\"\nkernel = \"cubic\"\n"));
  EXPECT_EQ(t.cell_size, s.cell_size);
  EXPECT_EQ(t.physics.mass, s.physics.mass);
  EXPECT_EQ(t.fluid_pos, s.fluid_pos);
  EXPECT_EQ(t.boundary_pos, s.boundary_pos);
}

TEST(SchemeCase, SetupCopiesTheScheme) {
  const SolverSetup s = build_setup(read("[scheme]\npreset = \"modern\"\nkernel = \"quintic\"\nintegrator = \"symplectic\"\n"
                                         "verlet_every = 9\ndiffusion_delta = 0.3\nviscosity = \"laminar\"\nnu = 3e-6\n"));
  const PhysicsParams& p = s.physics;
  EXPECT_EQ(p.kernel, KernelKind::quintic);
  EXPECT_EQ(p.density, DensityKind::continuity);
  EXPECT_EQ(p.diffusion, DiffusionKind::fourtakas);
  EXPECT_EQ(p.diffusion_delta, 0.3);
  EXPECT_EQ(p.viscosity, ViscosityKind::laminar);
  EXPECT_EQ(p.nu, 3e-6);
  EXPECT_EQ(p.integrator, IntegratorKind::symplectic);
  EXPECT_EQ(p.verlet_every, 9);
  EXPECT_EQ(p.time_step, TimeStepKind::dualsphysics);
  EXPECT_FALSE(p.paper_scheme());
}

TEST(SchemeCase, QuinticCellsAndTankFollowItsSupport) {
  const CaseConfig c = read("[scheme]\nkernel = \"quintic\"\n");
  const SolverSetup s = build_setup(c);
  const double h = 1.3 * 0.1;
  EXPECT_EQ(s.cell_size, 3 * h * (1 + kCellMargin));
  CaseConfig c0 = c;
  c0.tank->layers = 0;
  EXPECT_EQ(tank_layers(c0), 4);  // ceil(3 * 1.3)
  double per_axis[3];
  search_cell_count(c, per_axis);
  EXPECT_EQ(per_axis[0], std::ceil(2.0 / (3.0 * 1.3 * 0.1 * (1 + kCellMargin))));
  // Summation mass from the quintic's lattice sum, over its whole 3h support: the same as a sum
  // over a far larger square.
  const auto W = QuinticSpline<2, double>::make(h);
  double big = 0;
  for (int j = -20; j <= 20; ++j)
    for (int i = -20; i <= 20; ++i) big += W.w(double(i * i + j * j) * 0.01);
  EXPECT_NEAR(lattice_kernel_sum(2, 0.1, h, KernelKind::quintic), big, 1e-12 * big);
  EXPECT_EQ(s.physics.mass, 1000.0 / lattice_kernel_sum(2, 0.1, h, KernelKind::quintic));
  EXPECT_NE(s.physics.mass, build_setup(read("")).physics.mass);
}

TEST(SchemeCase, ContinuityMassAndHydrostaticDensity) {
  const CaseConfig c = read("[physics]\nrho0 = 998\n[scheme]\ndensity = \"continuity\"\nintegrator = \"symplectic\"\n");
  const SolverSetup s = build_setup(c);
  EXPECT_EQ(s.physics.mass, 998 * std::pow(0.1, 2));
  ASSERT_EQ(s.fluid_rho.size(), s.n_fluid());
  ASSERT_EQ(s.n_fluid(), 12u);  // 4 x 3
  const double B = s.physics.B, g = 9.81, gamma = 7;
  for (size_t i = 0; i < s.n_fluid(); ++i) {
    const double y = s.fluid_pos[2 * i + 1], depth = 0.3 - y;
    const double rho = 998 * std::pow(1 + 998 * g * depth / B, 1 / gamma);
    EXPECT_DOUBLE_EQ(s.fluid_rho[i], rho) << i;
    // The Tait pressure of that density is the hydrostatic one.
    EXPECT_NEAR(B * (std::pow(s.fluid_rho[i] / 998, gamma) - 1), 998 * g * depth, 1e-9 * 998 * g * 0.3);
  }
  // The bottom particle, at y = dx/2 under 0.25 m of water.
  EXPECT_DOUBLE_EQ(s.fluid_rho[0], 998 * std::pow(1 + 998 * 9.81 * 0.25 / B, 1 / 7.0));
  EXPECT_GT(s.fluid_rho[0], s.fluid_rho[s.n_fluid() - 1]);
}

TEST(SchemeCase, HydrostaticTopIsTheHighestBoxAbove) {
  // Two boxes side by side of different heights, and one on top of the first.
  const std::vector<Box> fluid = {{{0, 0, 0}, {1, 1, 0}}, {{1, 0, 0}, {2, 0.5, 0}}, {{0, 1, 0}, {0.5, 2, 0}}};
  const double rho0 = 1000, g = 10, B = 1e5, gamma = 7;
  auto expect = [&](double depth) { return rho0 * std::pow(1 + rho0 * g * depth / B, 1 / gamma); };
  EXPECT_DOUBLE_EQ(hydrostatic_density(fluid, 2, {0.25, 0.5, 0}, rho0, g, B, gamma), expect(1.5));  // under box 3
  EXPECT_DOUBLE_EQ(hydrostatic_density(fluid, 2, {0.75, 0.5, 0}, rho0, g, B, gamma), expect(0.5));
  EXPECT_DOUBLE_EQ(hydrostatic_density(fluid, 2, {1.5, 0.25, 0}, rho0, g, B, gamma), expect(0.25));
  EXPECT_EQ(hydrostatic_density(fluid, 2, {1.5, 0.25, 0}, rho0, 0, B, gamma), rho0);  // no gravity
  EXPECT_DOUBLE_EQ(hydrostatic_density(fluid, 1, {0.5, 0, 0}, rho0, g, B, gamma), expect(1.5));  // 1D: x is vertical
}

TEST(SchemeCase, ContinuityWithoutGravityStartsAtRho0) {
  const SolverSetup s =
      build_setup(read("[physics]\ngravity = [0, 0]\nc0 = 10\n[scheme]\ndensity = \"continuity\"\nintegrator = \"symplectic\"\n"));
  ASSERT_EQ(s.fluid_rho.size(), s.n_fluid());
  for (double r : s.fluid_rho) EXPECT_EQ(r, 1000.0);
}

// --- gauges ---

TEST(SchemeCase, GaugesUseTheRunsKernel) {
  const CaseConfig c = read("[scheme]\nkernel = \"quintic\"\n");
  const SolverSetup s = build_setup(c);
  EXPECT_EQ(make_gauge_context(c, s).kernel, KernelKind::quintic);
  EXPECT_EQ(make_gauge_context(read(""), build_setup(read(""))).kernel, KernelKind::cubic);

  // One fluid particle at the origin with pressure 5, a probe 2.5h away: outside the cubic's
  // support (NaN), inside the quintic's (5). Five more particles 2.5h apart along x: each has
  // neighbours only within 3h, so the front counts them with the quintic only.
  GaugeContext ctx;
  ctx.dim = 2;
  ctx.h = 0.1;
  ctx.dx = 0.05;
  ctx.mass = 1;
  Snapshot snap;
  snap.n_fluid = 5;
  for (int i = 0; i < 5; ++i) {
    snap.pos.insert(snap.pos.end(), {0.25 * i, 0, 0});
    snap.vel.insert(snap.vel.end(), {0, 0, 0});
    snap.rho.push_back(1000);
    snap.p.push_back(5);
  }
  GaugeSpec spec;
  spec.front_min_neighbours = 1;
  spec.probes = {{"q", {-0.25, 0, 0}}};
  const std::vector<std::string> cols = gauge_columns(spec, 2);
  auto col = [&](const std::vector<double>& row, const std::string& name) {
    return row[size_t(std::find(cols.begin(), cols.end(), name) - cols.begin())];
  };
  ctx.kernel = KernelKind::cubic;
  const std::vector<double> cubic = testing::reference_gauges(snap, spec, ctx);
  EXPECT_DOUBLE_EQ(gauge_query(spec, ctx).totals.support2, 4 * ctx.h * ctx.h);
  EXPECT_TRUE(std::isnan(col(cubic, "p_q")));
  EXPECT_TRUE(std::isnan(col(cubic, "x_front")));
  ctx.kernel = KernelKind::quintic;
  const std::vector<double> quintic = testing::reference_gauges(snap, spec, ctx);
  EXPECT_DOUBLE_EQ(gauge_query(spec, ctx).totals.support2, 9 * ctx.h * ctx.h);
  EXPECT_DOUBLE_EQ(col(quintic, "p_q"), 5.0);
  EXPECT_DOUBLE_EQ(col(quintic, "x_front"), 1.0 + 0.025);
}

// The program stops with exit 2 and one line naming key and value.
TEST(SchemeCase, ProgramExitsWith2) {
  struct Bad {
    std::string sets, expect;
  };
  const std::vector<Bad> bad = {
      {"--set scheme.kernel=quintc", "scheme.kernel = \"quintc\""},
      {"--set scheme.diffusion=fourtakas", "scheme.diffusion = \"fourtakas\""},
      {"--set scheme.nu=0", "scheme.nu = 0"},
      {"--set scheme.verlet_every=0", "scheme.verlet_every = 0"},
      {"--set scheme.diffusion_delta=2", "scheme.diffusion_delta = 2"},
  };
  for (const Bad& b : bad) {
    const std::string cmd = std::string(GRIDSPH_BINARY) + " check " + b.sets + " 2>&1";
    FILE* f = popen(cmd.c_str(), "r");
    ASSERT_NE(f, nullptr);
    std::string out;
    char buf[512];
    while (size_t n = fread(buf, 1, sizeof buf, f)) out.append(buf, n);
    const int st = pclose(f);
    ASSERT_TRUE(WIFEXITED(st)) << cmd;
    EXPECT_EQ(WEXITSTATUS(st), 2) << cmd << "\n" << out;
    EXPECT_NE(out.find(b.expect), std::string::npos) << cmd << "\n" << out;
  }
  const std::string ok = std::string(GRIDSPH_BINARY) + " check --set scheme.preset=modern >/dev/null 2>&1";
  const int st = std::system(ok.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0);
}

}  // namespace
}  // namespace gridsph
