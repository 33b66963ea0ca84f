// write_vtp / PvdWriter, read back by VTK itself (scripts/vtk_readback.py under Debian's
// python3-vtk9), i.e. the way ParaView will read them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "io/vtk_writer.hpp"
#include "support/source_files.hpp"

using gridsph::testing::source_file;

namespace fs = std::filesystem;
using gridsph::PvdWriter;
using gridsph::Snapshot;
using nlohmann::json;

namespace {

bool vtk_available() {
  static const bool ok = std::system("/usr/bin/python3 -c 'import vtk' >/dev/null 2>&1") == 0;
  return ok;
}

#define REQUIRE_VTK()                                                                           \
  if (!vtk_available())                                                                         \
  GTEST_SKIP() << "/usr/bin/python3 cannot 'import vtk' (install python3-vtk9): VTK readback skipped"

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() /
               (std::string("gridsph_io_") + info->test_suite_name() + "_" + info->name() + "_" +
                std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs the readback script; fails the test (and returns null) unless it exits 0 with JSON.
json readback(const std::string& args) {
  const std::string cmd =
      "/usr/bin/python3 " + source_file("scripts/vtk_readback.py") + " " + args;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) {
    ADD_FAILURE() << "popen failed: " << cmd;
    return nullptr;
  }
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int rc = ::pclose(p);
  if (rc != 0) {
    ADD_FAILURE() << cmd << " exited with " << rc << ", output: " << out;
    return nullptr;
  }
  return json::parse(out);
}

// n_fluid fluid particles on a line with distinct values, then n_boundary boundary ones.
Snapshot make_snapshot(int dim, size_t nf, size_t nb, double x0 = 0) {
  Snapshot s;
  s.dim = dim;
  s.t = 0.25;
  s.n_fluid = nf;
  s.n_boundary = nb;
  const size_t n = nf + nb;
  for (size_t i = 0; i < n; ++i) {
    const bool fluid = i < nf;
    s.pos.insert(s.pos.end(), {x0 + 0.01 * double(i), fluid ? 0.5 : -0.02, dim == 3 ? 0.1 * double(i) : 0.0});
    s.vel.insert(s.vel.end(), {fluid ? 1.0 + double(i) : 0.0, fluid ? -2.0 : 0.0, dim == 3 && fluid ? 0.5 : 0.0});
    s.rho.push_back(fluid ? 1000.0 + double(i) : 1000.0);
    s.p.push_back(fluid ? 10.0 * double(i) : 0.0);
    s.id.push_back(uint32_t(i));
    s.type.push_back(fluid ? 0 : 1);
  }
  return s;
}

void expect_range(const json& arr, int comp, double lo, double hi) {
  EXPECT_DOUBLE_EQ(arr["min"][comp].get<double>(), lo) << arr.dump();
  EXPECT_DOUBLE_EQ(arr["max"][comp].get<double>(), hi) << arr.dump();
}

void check_frame(const json& f, const Snapshot& s) {
  const size_t n = s.size(), nf = s.n_fluid;
  ASSERT_EQ(f["n_points"].get<size_t>(), n);
  EXPECT_EQ(f["n_verts"].get<size_t>(), n);
  const auto& a = f["arrays"];
  for (auto [name, comps] : {std::pair{"Points", 3}, {"velocity", 3}, {"density", 1}, {"pressure", 1},
                             {"type", 1}, {"id", 1}, {"speed", 1}}) {
    ASSERT_TRUE(a.contains(name)) << name << " missing in " << a.dump();
    EXPECT_EQ(a[name]["components"].get<int>(), comps) << name;
  }
  EXPECT_EQ(a["type"]["type"], "unsigned char");
  EXPECT_EQ(a["id"]["type"], "unsigned int");
  EXPECT_EQ(a["density"]["type"], "double");
  expect_range(a["Points"], 0, s.pos[0], s.pos[3 * (n - 1)]);
  expect_range(a["Points"], 2, 0.0, s.dim == 3 ? s.pos[3 * (n - 1) + 2] : 0.0);
  expect_range(a["density"], 0, 1000.0, 1000.0 + double(nf - 1));
  expect_range(a["pressure"], 0, 0.0, 10.0 * double(nf - 1));
  expect_range(a["type"], 0, 0.0, 1.0);
  expect_range(a["id"], 0, 0.0, double(n - 1));
  expect_range(a["velocity"], 1, -2.0, 0.0);
  const double vz = s.dim == 3 ? 0.5 : 0.0;
  expect_range(a["speed"], 0, 0.0, std::sqrt(double(nf) * double(nf) + 4.0 + vz * vz));
}

}  // namespace

TEST(IoVtk, HeaderDeclaresRawAppendedUInt64) {
  const auto d = temp_dir();
  const auto path = (d / "f.vtp").string();
  gridsph::write_vtp(path, make_snapshot(2, 3, 2));
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  EXPECT_NE(s.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  EXPECT_NE(s.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(s.find("byte_order=\"LittleEndian\""), std::string::npos);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  fs::remove_all(d);
}

TEST(IoVtk, ReadBack2D) {
  REQUIRE_VTK();
  const auto d = temp_dir();
  const auto s = make_snapshot(2, 6, 3, 100.0);  // absolute positions far from 0 stay as given
  const auto path = (d / "f2.vtp").string();
  gridsph::write_vtp(path, s);
  const json j = readback(path);
  ASSERT_FALSE(j.is_null());
  ASSERT_EQ(j["files"].size(), 1u);
  check_frame(j["files"][0], s);
  fs::remove_all(d);
}

TEST(IoVtk, ReadBack3D) {
  REQUIRE_VTK();
  const auto d = temp_dir();
  const auto s = make_snapshot(3, 7, 4);
  const auto path = (d / "f3.vtp").string();
  gridsph::write_vtp(path, s);
  const json j = readback(path);
  ASSERT_FALSE(j.is_null());
  check_frame(j["files"][0], s);
  fs::remove_all(d);
}

TEST(IoVtk, EmptySnapshotIsReadable) {
  REQUIRE_VTK();
  const auto d = temp_dir();
  const auto path = (d / "empty.vtp").string();
  gridsph::write_vtp(path, Snapshot{});
  const json j = readback(path);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["files"][0]["n_points"].get<int>(), 0);
  fs::remove_all(d);
}

TEST(IoVtk, InconsistentSnapshotThrowsAndKeepsOldFile) {
  const auto d = temp_dir();
  const auto path = (d / "f.vtp").string();
  gridsph::write_vtp(path, make_snapshot(2, 3, 0));
  const auto size_before = fs::file_size(path);
  auto bad = make_snapshot(2, 3, 0);
  bad.rho.pop_back();
  EXPECT_THROW(gridsph::write_vtp(path, bad), std::runtime_error);
  EXPECT_EQ(fs::file_size(path), size_before);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  fs::remove_all(d);
}

TEST(IoVtk, PvdTwoFramesReadBackWithTimes) {
  REQUIRE_VTK();
  const auto d = temp_dir();
  fs::create_directories(d / "frames");
  const double t0 = 0.1, t1 = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  const auto s0 = make_snapshot(2, 4, 2), s1 = make_snapshot(2, 5, 2);
  gridsph::write_vtp((d / "frames" / "f0.vtp").string(), s0);
  gridsph::write_vtp((d / "frames" / "f1.vtp").string(), s1);
  PvdWriter pvd((d / "run.pvd").string());
  pvd.add(t0, "frames/f0.vtp");
  pvd.write();  // as a run does after every frame
  pvd.add(t1, "frames/f1.vtp");
  pvd.write();
  const json j = readback((d / "run.pvd").string());
  ASSERT_FALSE(j.is_null());
  const auto& times = j["pvd"][(d / "run.pvd").string()];
  ASSERT_EQ(times.size(), 2u);
  EXPECT_EQ(times[0].get<double>(), t0);
  EXPECT_EQ(times[1].get<double>(), t1);
  ASSERT_EQ(j["files"].size(), 2u);
  check_frame(j["files"][0], s0);
  check_frame(j["files"][1], s1);
  fs::remove_all(d);
}

TEST(IoVtk, PvdLoadAndTruncate) {
  const auto d = temp_dir();
  const auto path = (d / "run & co.pvd").string();
  PvdWriter pvd(path);
  pvd.add(0.0, "a&b/f0.vtp");  // names are XML-escaped and come back unescaped
  pvd.add(0.1, "a&b/f1.vtp");
  pvd.add(0.1 + 0.2, "a&b/f2.vtp");
  pvd.write();
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  auto loaded = PvdWriter::load(path);
  ASSERT_EQ(loaded.frames().size(), 3u);
  EXPECT_EQ(loaded.frames()[2].time, 0.1 + 0.2);  // exact round trip
  EXPECT_EQ(loaded.frames()[1].file, "a&b/f1.vtp");
  loaded.truncate_after(0.1);
  ASSERT_EQ(loaded.frames().size(), 2u);
  loaded.add(0.2, "a&b/g2.vtp");
  loaded.write();
  const auto again = PvdWriter::load(path);
  ASSERT_EQ(again.frames().size(), 3u);
  EXPECT_EQ(again.frames()[2].file, "a&b/g2.vtp");
  EXPECT_EQ(again.frames()[2].time, 0.2);
  EXPECT_THROW(PvdWriter::load((d / "missing.pvd").string()), std::runtime_error);
  fs::remove_all(d);
}
