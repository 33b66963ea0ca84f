// Case files: every class of bad input is an InputError that names file, line, key and value;
// overrides; the round trip through write_case_toml; the shipped cases.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "case/builtin_cases.hpp"
#include "case/case_reader.hpp"
#include "case/input_error.hpp"
#include "case/particle_builder.hpp"
#include "support/source_files.hpp"

using gridsph::testing::source_file;

namespace gridsph {
namespace {

// A small valid 2D case; line numbers below refer to this text (line 1 is "[case]").
const std::string kBase =
    "[case]\n"                     // 1
    "dimension = 2\n"              // 2
    "[domain]\n"                   // 3
    "min = [-0.5, -0.5]\n"         // 4
    "max = [1.5, 1.5]\n"           // 5
    "[resolution]\n"               // 6
    "dx = 0.1\n"                   // 7
    "[[fluid]]\n"                  // 8
    "min = [0.0, 0.0]\n"           // 9
    "max = [0.4, 0.3]\n"           // 10
    "[tank]\n"                     // 11
    "min = [0.0, 0.0]\n"           // 12
    "max = [0.6, 0.5]\n"           // 13
    "layers = 1\n";                // 14

// Replaces the first occurrence of `from` in kBase by `to`.
std::string with(const std::string& from, const std::string& to, std::string text = kBase) {
  size_t p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return text.replace(p, from.size(), to);
}

// Reads `text` (source "t.toml"), expects an InputError whose message contains every part.
InputError expect_error(const std::string& text, const std::vector<std::string>& parts,
                        const std::vector<std::string>& sets = {}) {
  try {
    CaseConfig c = read_case_string(text, "t.toml", sets);
    build_setup(c);
  } catch (const InputError& e) {
    std::string w = e.what();
    for (const auto& p : parts) EXPECT_NE(w.find(p), std::string::npos) << "'" << p << "' not in: " << w;
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", 0, "", "", "");
}

TEST(CaseReader, BaseCaseIsValid) {
  CaseConfig c = read_case_string(kBase, "t.toml");
  EXPECT_EQ(c.dim, 2);
  EXPECT_EQ(c.source, "t.toml");
  EXPECT_DOUBLE_EQ(c.dx, 0.1);
  EXPECT_DOUBLE_EQ(c.h_factor, 1.3);
  EXPECT_DOUBLE_EQ(c.physics.gravity[1], -9.81);
  EXPECT_DOUBLE_EQ(c.physics.gravity[0], 0);
  ASSERT_TRUE(c.tank);
  EXPECT_EQ(c.tank->layers, 1);
  EXPECT_TRUE(c.tank->open_top);
}

TEST(CaseReader, MessageFormat) {
  InputError e("cases/x.toml", 12, "resolution.dx", "-1", "must be > 0");
  EXPECT_STREQ(e.what(), "cases/x.toml:12: resolution.dx = -1: must be > 0");
}

TEST(CaseReader, SyntaxError) {
  InputError e = expect_error(with("dx = 0.1\n", "dx = = 0.1\n"), {"t.toml:7:"});
  EXPECT_EQ(e.line, 7);
}

TEST(CaseReader, UnknownKeySuggestsClosest) {
  InputError e = expect_error(with("dx = 0.1\n", "dx = 0.1\nh_factr = 1.2\n"),
                              {"t.toml:8:", "resolution.h_factr", "1.2", "did you mean 'resolution.h_factor'"});
  EXPECT_EQ(e.key, "resolution.h_factr");
}

TEST(CaseReader, UnknownKeyInArrayOfTables) {
  expect_error(with("max = [0.4, 0.3]\n", "max = [0.4, 0.3]\nmaxx = 1\n"),
               {"t.toml:11:", "fluid[0].maxx", "did you mean 'fluid[0].max'"});
}

TEST(CaseReader, UnknownSection) {
  InputError e = expect_error(kBase + "[phisics]\nrho0 = 1000\n", {"t.toml:15:", "phisics", "did you mean 'physics'"});
  EXPECT_EQ(e.line, 15);
}

TEST(CaseReader, WrongType) {
  InputError e = expect_error(with("dx = 0.1", "dx = \"small\""),
                              {"t.toml:7:", "resolution.dx", "\"small\"", "must be a number"});
  EXPECT_EQ(e.key, "resolution.dx");
  // An integer is fine where a float is expected.
  EXPECT_DOUBLE_EQ(read_case_string(with("max = [1.5, 1.5]", "max = [2, 2]"), "t.toml").domain.max[0], 2.0);
  // A float is not fine where an integer is expected.
  expect_error(with("layers = 1", "layers = 1.5"), {"t.toml:14:", "tank.layers", "1.5", "integer"});
  expect_error(with("layers = 1", "open_top = 1"), {"t.toml:14:", "tank.open_top", "true or false"});
}

TEST(CaseReader, WrongArrayLength) {
  expect_error(with("min = [-0.5, -0.5]", "min = [-0.5, -0.5, -0.5]"),
               {"t.toml:4:", "domain.min", "[-0.5, -0.5, -0.5]", "must have 2 numbers"});
  expect_error(with("min = [-0.5, -0.5]", "min = -0.5"), {"t.toml:4:", "domain.min", "array"});
}

TEST(CaseReader, DxMustBePositive) {
  InputError e = expect_error(with("dx = 0.1", "dx = -1"), {"t.toml:7: resolution.dx = -1: must be > 0"});
  EXPECT_EQ(e.line, 7);
  EXPECT_EQ(e.value, "-1");
  expect_error(with("dx = 0.1", "dx = 0.0"), {"t.toml:7:", "resolution.dx", "0.0", "must be > 0"});
  expect_error(with("dx = 0.1\n", ""), {"t.toml:6:", "resolution.dx", "required"});
}

TEST(CaseReader, HFactorOutOfRange) {
  expect_error(with("dx = 0.1", "dx = 0.1\nh_factor = 3.0"), {"t.toml:8:", "resolution.h_factor", "3.0", "[1.0, 2.5]"});
  expect_error(with("dx = 0.1", "dx = 0.1\nh_factor = 0.9"), {"t.toml:8:", "resolution.h_factor", "0.9"});
  EXPECT_NO_THROW(read_case_string(with("dx = 0.1", "dx = 0.1\nh_factor = 2.5"), "t.toml"));
}

TEST(CaseReader, NegativeDensity) {
  expect_error(kBase + "[physics]\nrho0 = -1000.0\n", {"t.toml:16:", "physics.rho0", "-1000.0", "must be > 0"});
}

TEST(CaseReader, OtherRanges) {
  expect_error(kBase + "[time]\ncourant = 1.5\n", {"t.toml:16:", "time.courant", "1.5"});
  expect_error(kBase + "[physics]\ngamma = 0.5\n", {"t.toml:16:", "physics.gamma", ">= 1"});
  expect_error(kBase + "[run]\nprecision = \"quad\"\n", {"t.toml:16:", "run.precision", "\"quad\""});
  expect_error(kBase + "[gauges]\n[[gauges.probe]]\nname = \"a b\"\nposition = [0, 0]\n",
               {"t.toml:17:", "gauges.probe[0].name", "\"a b\"", "identifier"});
  expect_error(kBase + "[[gauges.probe]]\nname = \"p\"\nposition = [0, 0]\n[[gauges.probe]]\nname = \"p\"\nposition = [0, 0]\n",
               {"t.toml:19:", "gauges.probe[1].name", "another probe"});
  expect_error(with("dimension = 2", "dimension = 4"), {"t.toml:2:", "case.dimension", "4", "1, 2 or 3"});
  expect_error(with("max = [1.5, 1.5]", "max = [1.5, -1.0]"), {"t.toml:5:", "domain.max", "> min"});
}

TEST(CaseReader, NoFluidParticle) {
  // A box thinner than dx/2 holds no lattice point.
  expect_error(with("max = [0.4, 0.3]", "max = [0.4, 0.04]"), {"t.toml:10:", "fluid[0].max", "no fluid particle"});
  // No [[fluid]] at all.
  std::string none = with("[[fluid]]\nmin = [0.0, 0.0]\nmax = [0.4, 0.3]\n", "");
  expect_error(none, {"t.toml", "fluid", "no fluid particle"});
  // Fluid lying wholly on top of a wall: every particle is removed.
  expect_error(kBase + "[[wall]]\nmin = [0.0, 0.0]\nmax = [0.4, 0.3]\n", {"t.toml", "fluid", "no fluid particle"});
}

TEST(CaseReader, FluidOutsideDomain) {
  expect_error(with("max = [0.4, 0.3]", "max = [2.0, 0.3]"), {"t.toml:10:", "fluid[0].max", "[2.0, 0.3]", "outside the domain"});
  // The tank's wall layers must fit in the domain as well, and extra walls too.
  expect_error(with("min = [-0.5, -0.5]", "min = [-0.05, -0.5]"), {"t.toml:13:", "tank.max", "does not fit"});
  expect_error(kBase + "[[wall]]\nmin = [1.0, 1.0]\nmax = [2.0, 1.1]\n", {"t.toml:17:", "wall[0].max", "outside the domain"});
}

TEST(CaseReader, TooLargeForMemory) {
  std::string big = with("dx = 0.1", "dx = 1e-6");  // ~2e12 particles in 2D
  InputError e = expect_error(big, {"t.toml:7:", "resolution.dx = 1e-06", "memory"});
  EXPECT_EQ(e.key, "resolution.dx");
}

TEST(CaseReader, SetOverridesValues) {
  CaseConfig c = read_case_string(kBase, "t.toml",
                                  {"resolution.dx=0.05", "time.t_end=0.5", "run.precision=grid", "run.backend=\"cuda\"",
                                   "fluid[0].max=[0.3, 0.2]", "physics.clamp_negative_pressure=false", "case.name=my case"});
  EXPECT_DOUBLE_EQ(c.dx, 0.05);
  EXPECT_DOUBLE_EQ(c.time.t_end, 0.5);
  EXPECT_EQ(c.run.precision, "grid");
  EXPECT_EQ(c.run.backend, "cuda");
  EXPECT_DOUBLE_EQ(c.fluid[0].max[0], 0.3);
  EXPECT_FALSE(c.physics.clamp_negative_pressure);
  EXPECT_EQ(c.name, "my case");
}

TEST(CaseReader, BadSetKey) {
  InputError e = expect_error(kBase, {"--set", "resolution.dxx", "did you mean 'resolution.dx'"}, {"resolution.dxx=0.1"});
  EXPECT_EQ(e.key, "resolution.dxx");
  expect_error(kBase, {"--set", "resolutoin.dx", "did you mean 'resolution'"}, {"resolutoin.dx=0.1"});
  expect_error(kBase, {"--set", "fluid[3].min", "number 3"}, {"fluid[3].min=[0, 0]"});
  expect_error(kBase, {"--set", "KEY=VALUE"}, {"resolution.dx"});
}

TEST(CaseReader, SetIsValidated) {
  InputError e = expect_error(kBase, {"t.toml", "resolution.dx = -1", "must be > 0", "--set"}, {"resolution.dx=-1"});
  EXPECT_EQ(e.line, 0);
  expect_error(kBase, {"run.precision", "\"quad\"", "--set"}, {"run.precision=quad"});
  expect_error(kBase, {"resolution.dx", "\"abc\"", "must be a number", "--set"}, {"resolution.dx=abc"});
}

// Compares every field of two cases exactly.
void expect_same(const CaseConfig& a, const CaseConfig& b) {
  auto box = [](const Box& x, const Box& y) { return x.min == y.min && x.max == y.max; };
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.dim, b.dim);
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_TRUE(box(a.domain, b.domain));
  EXPECT_EQ(a.dx, b.dx);
  EXPECT_EQ(a.h_factor, b.h_factor);
  ASSERT_EQ(a.fluid.size(), b.fluid.size());
  for (size_t i = 0; i < a.fluid.size(); ++i) EXPECT_TRUE(box(a.fluid[i], b.fluid[i]));
  ASSERT_EQ(bool(a.tank), bool(b.tank));
  if (a.tank) {
    EXPECT_TRUE(box(a.tank->inner, b.tank->inner));
    EXPECT_EQ(a.tank->layers, b.tank->layers);
    EXPECT_EQ(a.tank->open_top, b.tank->open_top);
  }
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (size_t i = 0; i < a.walls.size(); ++i) EXPECT_TRUE(box(a.walls[i], b.walls[i]));
  const PhysicsSpec &p = a.physics, &q = b.physics;
  EXPECT_EQ(p.rho0, q.rho0);
  EXPECT_EQ(p.gravity, q.gravity);
  EXPECT_EQ(p.c0_factor, q.c0_factor);
  EXPECT_EQ(p.c0, q.c0);
  EXPECT_EQ(p.h_max, q.h_max);
  EXPECT_EQ(p.gamma, q.gamma);
  EXPECT_EQ(p.alpha, q.alpha);
  EXPECT_EQ(p.beta, q.beta);
  EXPECT_EQ(p.phi_factor, q.phi_factor);
  EXPECT_EQ(p.clamp_negative_pressure, q.clamp_negative_pressure);
  EXPECT_EQ(p.wall_D, q.wall_D);
  EXPECT_EQ(p.wall_r0_factor, q.wall_r0_factor);
  EXPECT_EQ(a.time.t_end, b.time.t_end);
  EXPECT_EQ(a.time.courant, b.time.courant);
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.output_interval, b.time.output_interval);
  EXPECT_EQ(a.time.frame_every, b.time.frame_every);
  EXPECT_EQ(a.time.checkpoint_interval, b.time.checkpoint_interval);
  EXPECT_EQ(a.run.precision, b.run.precision);
  EXPECT_EQ(a.run.backend, b.run.backend);
  EXPECT_EQ(a.run.threads, b.run.threads);
  EXPECT_EQ(a.gauges.a, b.gauges.a);
  EXPECT_EQ(a.gauges.front_min_neighbours, b.gauges.front_min_neighbours);
  EXPECT_EQ(a.gauges.column_band, b.gauges.column_band);
  EXPECT_EQ(a.gauges.column_wall_x, b.gauges.column_wall_x);
  ASSERT_EQ(a.gauges.probes.size(), b.gauges.probes.size());
  for (size_t i = 0; i < a.gauges.probes.size(); ++i) {
    EXPECT_EQ(a.gauges.probes[i].name, b.gauges.probes[i].name);
    EXPECT_EQ(a.gauges.probes[i].position, b.gauges.probes[i].position);
  }
}

TEST(CaseReader, RoundTripThroughWriteCaseToml) {
  // Values that need all 17 digits, an awkward name, every section.
  const std::string text =
      "[case]\nname = \"odd \\\"name\\\" \\\\ here\"\ndimension = 3\norigin = [0.1, 0.2, 12345.678901234567]\n"
      "[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\n"
      "[resolution]\ndx = 0.030000000000000002\nh_factor = 1.2345678901234567\n"
      "[[fluid]]\nmin = [0, 0, 0]\nmax = [0.3, 0.2, 0.1]\n"
      "[[fluid]]\nmin = [0.2, 0, 0]\nmax = [0.4, 0.1, 0.1]\n"
      "[tank]\nmin = [0, 0, 0]\nmax = [0.5, 0.5, 0.5]\nlayers = 2\nopen_top = false\n"
      "[[wall]]\nmin = [-0.9, -0.9, -0.9]\nmax = [-0.8, -0.8, -0.8]\n"
      "[physics]\nrho0 = 998.2\ngravity = [0.1, -0.2, -9.80665]\nc0_factor = 12\nc0 = 0\nh_max = 0.3\n"
      "gamma = 7.5\nalpha = 0.01\nbeta = 0\nphi_factor = 0.1\nclamp_negative_pressure = false\nwall_D = 1e-300\n"
      "wall_r0_factor = 0.9\n"
      "[time]\nt_end = 1e-3\ncourant = 0.3\ndt = 1.5e-7\noutput_interval = 1e-4\nframe_every = 0\n"
      "checkpoint_interval = 2.5e-4\n"
      "[run]\nprecision = \"gridf\"\nbackend = \"cuda\"\nthreads = 7\n"
      "[gauges]\na = 0.05715\nfront_min_neighbours = 3\ncolumn_band = 0.01\ncolumn_wall_x = -0.3\n"
      "[[gauges.probe]]\nname = \"p1\"\nposition = [0.1, 0.1, 0.1]\n"
      "[[gauges.probe]]\nname = \"p_2\"\nposition = [0.2, 0.2, 0.2]\n";
  CaseConfig a = read_case_string(text, "rt.toml");
  CaseConfig b = read_case_string(write_case_toml(a), "rt.toml");
  expect_same(a, b);
  EXPECT_EQ(write_case_toml(a), write_case_toml(b));
  // Defaults too: a case written out with every default explicit reads back the same.
  CaseConfig c = read_case_string(kBase, "t.toml");
  expect_same(c, read_case_string(write_case_toml(c), "t.toml"));
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CaseReader, DefaultCaseIsTheShippedFile) {
  EXPECT_EQ(std::string(default_case_toml()), read_file(source_file("cases/dam_break_2d.toml")));
}

TEST(CaseReader, FileErrors) {
  InputError e = expect_error("", {"t.toml", "case.dimension", "required"});
  try {
    read_case_file("/nonexistent/x.toml");
    ADD_FAILURE();
  } catch (const InputError& e2) {
    EXPECT_NE(std::string(e2.what()).find("/nonexistent/x.toml"), std::string::npos);
  }
}


// [[measure.*]]: errors name the table, key and value; the resolved tables read back to the same text.
TEST(CaseReader, MeasureTables) {
  expect_error(kBase + "[[measure.point]]\nname = \"a b\"\nat = [[0.1, 0.1]]\n",
               {"t.toml:16:", "measure.point[0].name", "\"a b\""});
  expect_error(kBase + "[[measure.point]]\nname = \"p\"\nat = [[0.1, 9.0]]\n",
               {"t.toml:17:", "measure.point[0].at", "outside [domain]"});
  expect_error(kBase + "[[measure.point]]\nname = \"p\"\nat = [[0.1, 0.1, 0.1]]\n",
               {"measure.point[0].at", "points of 2 numbers"});
  expect_error(kBase + "[[measure.point]]\nname = \"p\"\nat = [[0.1, 0.1]]\nevery = 0.1\nevery_steps = 2\n",
               {"measure.point[0].every_steps", "one rate"});
  expect_error(kBase + "[[measure.point]]\nname = \"p\"\nat = [[0.1, 0.1]]\n[[measure.elevation]]\nname = \"p\"\nat = [[0.1]]\n",
               {"measure.elevation[0].name", "another measure"});
  expect_error(kBase + "[[measure.point]]\nname = \"p\"\nat = [[0.1, 0.1]]\nface = \"disc\"\n",
               {"measure.point[0].face_size", "required"});
  expect_error(kBase + "[[measure.elevation]]\nname = \"e\"\nat = [[0.1]]\nfrom = 1.0\nto = 0.5\n",
               {"measure.elevation[0].to", "> from"});
  expect_error(kBase + "[[measure.flow]]\nname = \"q\"\ncentre = [0.1, 0.1]\nnormal = [0, 0]\nsize = [0.2]\n",
               {"measure.flow[0].normal", "zero vector"});
  expect_error(kBase + "[[measure.flow]]\nname = \"q\"\ncentre = [0.1, 0.1]\nnormal = [1, 0]\n",
               {"measure.flow[0].size", "required"});
  expect_error(kBase + "[[measure.pont]]\nname = \"q\"\n", {"measure.pont", "did you mean 'measure.point'"});
  const std::string text = kBase +
                           "[[measure.point]]\nname = \"line\"\nfrom = [0.1, 0.0]\nto = [0.1, 0.3]\nn = 7\nevery_steps = 1\n"
                           "[[measure.point]]\nname = \"sensor\"\nat = [[0.6, 0.1], [0.6, 0.2]]\nface = \"square\"\n"
                           "face_size = 0.01\nface_normal = [-2, 0]\nevery = 0.001\n"
                           "[[measure.elevation]]\nname = \"level\"\nat = [[0.2], [0.4]]\nthreshold = 0.4\n"
                           "[[measure.flow]]\nname = \"q\"\ncentre = [0.3, 0.2]\nnormal = [1, 1]\nsize = [0.4]\n";
  const CaseConfig a = read_case_string(text, "t.toml");
  ASSERT_EQ(a.measures.points.size(), 2u);
  EXPECT_EQ(a.measures.points[0].n, 7);
  EXPECT_EQ(a.measures.points[0].every.steps, 1);
  EXPECT_EQ(a.measures.points[1].face_normal[0], -1.0);
  EXPECT_EQ(a.measures.elevations[0].every.seconds, a.time.output_interval);  // the default rate
  EXPECT_EQ(a.measures.elevations[0].from, -0.5);  // the domain's vertical extent
  EXPECT_NEAR(a.measures.flows[0].normal[1], std::sqrt(0.5), 1e-15);
  const std::string once = write_case_toml(a);
  EXPECT_EQ(write_case_toml(read_case_string(once, "case.toml")), once);
}

}  // namespace
}  // namespace gridsph
