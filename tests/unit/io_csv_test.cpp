// CsvWriter: exact round trip of doubles, per-row flushing, and resume (append + truncate).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include "io/csv_writer.hpp"

namespace fs = std::filesystem;
using gridsph::CsvWriter;
using gridsph::read_csv;

namespace {

fs::path temp_file(const char* name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() /
               (std::string("gridsph_csv_") + info->name() + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d / name;
}

const std::vector<std::string> kHeader = {"t", "a", "b"};

void write_series(const std::string& path, int rows) {
  CsvWriter w;
  w.open(path, kHeader);
  for (int i = 0; i < rows; ++i) w.row({0.1 * i, double(i), -double(i) / 3.0});
}

}  // namespace

TEST(IoCsv, RoundTripIsBitExact) {
  const auto path = temp_file("rt.csv").string();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> vals = {0.1, 1.0 / 3.0, 1e-300, -0.0, 123456789.123456789, 5e-324, -inf, inf, nan};
  std::vector<std::string> header;
  for (size_t i = 0; i < vals.size(); ++i) {
    std::string name = "c";  // (not "c" + to_string: GCC 12 warns falsely, -Wrestrict)
    name += std::to_string(i);
    header.push_back(name);
  }
  {
    CsvWriter w;
    w.open(path, header);
    w.row(vals);
    // Flushed per row: readable before the writer is closed.
    const auto t = read_csv(path);
    ASSERT_EQ(t.rows.size(), 1u);
  }
  const auto t = read_csv(path);
  EXPECT_EQ(t.header, header);
  ASSERT_EQ(t.rows.size(), 1u);
  for (size_t i = 0; i + 1 < vals.size(); ++i) {
    EXPECT_EQ(t.rows[0][i], vals[i]) << i;
    EXPECT_EQ(std::signbit(t.rows[0][i]), std::signbit(vals[i])) << i;
  }
  EXPECT_TRUE(std::isnan(t.rows[0].back()));
}

TEST(IoCsv, RowLengthMustMatchHeader) {
  const auto path = temp_file("len.csv").string();
  CsvWriter w;
  w.open(path, kHeader);
  EXPECT_THROW(w.row({1.0, 2.0}), std::invalid_argument);
}

TEST(IoCsv, AppendKeepsRowsUpToTimeAndTruncatesTheRest) {
  const auto path = temp_file("g.csv").string();
  write_series(path, 6);  // t = 0, 0.1, ..., 0.5
  CsvWriter w;
  // 0.1 * 3 = 0.30000000000000004 > 0.3: kept thanks to the tolerance.
  EXPECT_EQ(w.open_append(path, kHeader, 0.3), 4u);
  w.row({0.35, 7.0, 8.0});
  w.close();
  const auto t = read_csv(path);
  ASSERT_EQ(t.rows.size(), 5u);
  EXPECT_EQ(t.rows[3][0], 0.1 * 3);
  EXPECT_EQ(t.rows[3][2], -1.0);
  EXPECT_EQ(t.rows[4], (std::vector<double>{0.35, 7.0, 8.0}));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(IoCsv, AppendDropsAnInterruptedLastLine) {
  const auto path = temp_file("cut.csv").string();
  write_series(path, 3);
  { std::ofstream(path, std::ios::app) << "0.3,1"; }  // a crash in the middle of a row
  CsvWriter w;
  EXPECT_EQ(w.open_append(path, kHeader, 10.0), 3u);
  w.row({0.3, 1.0, 2.0});
  w.close();
  const auto t = read_csv(path);
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.rows[3][2], 2.0);
}

TEST(IoCsv, AppendChecksHeaderAndCreatesMissingFile) {
  const auto path = temp_file("h.csv").string();
  write_series(path, 2);
  CsvWriter w;
  EXPECT_THROW(w.open_append(path, {"t", "a", "c"}, 1.0), std::runtime_error);
  EXPECT_EQ(read_csv(path).rows.size(), 2u);  // a refused resume leaves the file alone

  const auto fresh = (fs::path(path).parent_path() / "new.csv").string();
  EXPECT_EQ(w.open_append(fresh, kHeader, 1.0), 0u);
  w.row({0.0, 1.0, 2.0});
  w.close();
  const auto t = read_csv(fresh);
  EXPECT_EQ(t.header, kHeader);
  EXPECT_EQ(t.rows.size(), 1u);
}
