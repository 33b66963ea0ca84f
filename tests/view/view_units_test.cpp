// The view's pieces that need no window: the .vtp reader against our writer, the colouring
// rule, the camera's documented framing. (The window itself: tests/cli/test_view.py.)
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/vtk_writer.hpp"
#include "view/camera.hpp"
#include "view/colormap.hpp"
#include "view/vertex_fill.hpp"
#include "io/vtp_reader.hpp"

namespace fs = std::filesystem;
using namespace gridsph;
using namespace gridsph::view;

namespace {

Snapshot sample(size_t nf, size_t nb) {
  Snapshot s;
  s.dim = 3;
  s.n_fluid = nf;
  s.n_boundary = nb;
  const size_t n = nf + nb;
  for (size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) {
      s.pos.push_back(571.5 + 1e-3 * double(i) + 0.1 * d + 1.0 / 3.0);
      s.vel.push_back(i < nf ? 0.01 * double(i) - 0.3 * d : 0.0);
    }
    s.rho.push_back(i < nf ? 1000 + std::sin(double(i)) : 1000);
    s.p.push_back(i < nf ? 10 * double(i) + 0.125 : 0);
    s.id.push_back(uint32_t(i));
    s.type.push_back(i < nf ? 0 : 1);
  }
  return s;
}

fs::path temp_file(const char* name) {
  return fs::temp_directory_path() / (std::string("gridsph_view_") + name + "_" + std::to_string(::getpid()));
}

}  // namespace

TEST(VtpReader, ReadsBackWhatTheWriterWroteBitForBit) {
  const Snapshot s = sample(37, 11);
  const auto path = temp_file("roundtrip.vtp");
  write_vtp(path.string(), s);
  const Snapshot r = read_vtp(path.string(), 3);
  fs::remove(path);
  ASSERT_EQ(r.size(), s.size());
  EXPECT_EQ(r.n_fluid, 37u);
  EXPECT_EQ(r.n_boundary, 11u);
  EXPECT_EQ(std::memcmp(r.pos.data(), s.pos.data(), s.pos.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(r.vel.data(), s.vel.data(), s.vel.size() * sizeof(double)), 0);
  EXPECT_EQ(r.rho, s.rho);
  EXPECT_EQ(r.p, s.p);
  EXPECT_EQ(r.id, s.id);
  EXPECT_EQ(r.type, s.type);
}

TEST(VtpReader, RefusesATruncatedOrForeignFile) {
  const auto path = temp_file("bad.vtp");
  write_vtp(path.string(), sample(5, 2));
  const auto size = fs::file_size(path);
  fs::resize_file(path, size - 100);
  EXPECT_THROW(read_vtp(path.string(), 2), std::runtime_error);
  {
    std::ofstream(path) << "<VTKFile type=\"UnstructuredGrid\"/>";
  }
  EXPECT_THROW(read_vtp(path.string(), 2), std::runtime_error);
  fs::remove(path);
  EXPECT_THROW(read_vtp(path.string(), 2), std::runtime_error);
}

TEST(Colouring, RangeAndColourFollowTheDocumentedRule) {
  const float v[] = {2.0f, 4.0f, 3.0f};
  const auto sp = field_range(ColorField::speed, v, 3, 1);
  EXPECT_EQ(sp.lo, 0.0);
  EXPECT_EQ(sp.hi, 4.0);
  const auto de = field_range(ColorField::density, v, 3, 1);
  EXPECT_EQ(de.lo, 2.0);
  EXPECT_EQ(de.hi, 4.0);
  const float zero[] = {0.0f, 0.0f};
  const auto z = field_range(ColorField::speed, zero, 2, 1);
  EXPECT_EQ(z.hi, z.lo + 1);  // empty range: everything gets the first colour
  EXPECT_EQ(color_of(0.0, sp), kViridis[0]);
  EXPECT_EQ(color_of(4.0, sp), kViridis[255]);
  EXPECT_EQ(color_of(1.0, sp), kViridis[64]);
  EXPECT_EQ(color_of(-1.0, sp), kViridis[0]);
  EXPECT_NE(kViridis[0], kBackgroundRgb);
  const auto ticks = bar_ticks({0, 1.105});
  EXPECT_EQ(ticks.front(), 0.0);
  EXPECT_EQ(ticks.back(), 1.105);
  EXPECT_GE(ticks.size(), 3u);
  EXPECT_EQ(parse_field("pressure"), ColorField::pressure);
  EXPECT_THROW(parse_field("vorticity"), std::invalid_argument);
  EXPECT_EQ(next_field(ColorField::density, false), ColorField::speed);
  EXPECT_EQ(next_field(ColorField::density, true), ColorField::distance);
}

TEST(VertexFill, PositionsRelativeToTheOriginAndFieldOfFluidOnly) {
  const Snapshot s = sample(4, 2);
  const double origin[3] = {571.5, 571.5, 571.5};
  std::vector<float> v;
  const auto r = fill_vertices(s, ColorField::pressure, {}, origin, v);
  ASSERT_EQ(v.size(), 4u * 6);
  EXPECT_FLOAT_EQ(v[0], float(s.pos[0] - 571.5));
  EXPECT_FLOAT_EQ(v[4 * 3 + 3], float(s.p[3]));
  EXPECT_EQ(v[4 * 5 + 3], 0.0f);  // boundary
  EXPECT_EQ(r.hi, double(float(s.p[3])));
  EXPECT_THROW(fill_vertices(s, ColorField::distance, {}, origin, v), std::invalid_argument);
}

TEST(Camera, TwoDFramingIsTheDocumentedOne) {
  // a box 0.2 x 0.3 around the origin, plot area 800 x 600: s = min(800 / 0.22, 600 / 0.33)
  Camera c;
  const double lo[3] = {-0.1, -0.15, 0}, hi[3] = {0.1, 0.15, 0};
  c.frame(2, lo, hi);
  Viewport vp;
  vp.w = 800;
  vp.h = 600;
  const double s = std::min(800 / 0.22, 600 / 0.33);
  EXPECT_NEAR(c.pixel_scale(vp), s, 1e-9 * s);
  const auto m = c.matrix(vp);
  // (x, y) -> window pixel (W/2 + x s, H/2 + y s) from the bottom left
  const double x = 0.05, y = -0.1;
  const double ndc_x = m[0] * x + m[4] * y + m[12], ndc_y = m[1] * x + m[5] * y + m[13];
  EXPECT_NEAR((ndc_x + 1) * 400, 400 + x * s, 1e-3);
  EXPECT_NEAR((ndc_y + 1) * 300, 300 + y * s, 1e-3);
  // zoom about a point keeps that point where it is; reset restores the framing
  c.zoom(2.0, 100, 100, vp);
  EXPECT_NEAR(c.pixel_scale(vp), 2 * s, 1e-9 * s);
  c.drag(30, -20, false, vp);
  c.reset();
  EXPECT_NEAR(c.pixel_scale(vp), s, 1e-9 * s);
  EXPECT_EQ(c.matrix(vp), m);
}

TEST(Camera, ThreeDSeesTheWholeBox) {
  Camera c;
  const double lo[3] = {-1, -0.5, -0.25}, hi[3] = {1, 0.5, 0.25};
  c.frame(3, lo, hi);
  Viewport vp;
  vp.w = 800;
  vp.h = 600;
  const auto m = c.matrix(vp);
  for (int k = 0; k < 8; ++k) {
    const double p[3] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]};
    double clip[4];
    for (int r = 0; r < 4; ++r) clip[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
    ASSERT_GT(clip[3], 0);
    for (int r = 0; r < 3; ++r) EXPECT_LE(std::abs(clip[r] / clip[3]), 1.0) << "corner " << k;
  }
}
