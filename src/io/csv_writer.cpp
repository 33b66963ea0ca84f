#include "io/csv_writer.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace gridsph {

namespace {

std::string join(const std::vector<std::string>& cols) {
  std::string r;
  for (size_t i = 0; i < cols.size(); ++i) r += (i ? "," : "") + cols[i];
  return r;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> r;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      r.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  r.push_back(cur);
  return r;
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return *end == '\0';
}

// Splits a file into its complete lines; a last line without '\n' was cut by a crash and is dropped.
std::vector<std::string> complete_lines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string all = ss.str();
  std::vector<std::string> lines;
  size_t b = 0;
  for (size_t e; (e = all.find('\n', b)) != std::string::npos; b = e + 1) lines.push_back(all.substr(b, e - b));
  return lines;
}

}  // namespace

CsvWriter::~CsvWriter() { close(); }

CsvWriter::CsvWriter(CsvWriter&& o) noexcept
    : f_(std::exchange(o.f_, nullptr)), path_(std::move(o.path_)), header_(std::move(o.header_)) {}

CsvWriter& CsvWriter::operator=(CsvWriter&& o) noexcept {
  if (this != &o) {
    close();
    f_ = std::exchange(o.f_, nullptr);
    path_ = std::move(o.path_);
    header_ = std::move(o.header_);
  }
  return *this;
}

void CsvWriter::open(const std::string& path, const std::vector<std::string>& header) {
  close();
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw std::runtime_error(fmt::format("cannot open {}: {}", path, std::strerror(errno)));
  path_ = path;
  header_ = header;
  const std::string line = join(header) + "\n";
  if (std::fputs(line.c_str(), f_) < 0 || std::fflush(f_) != 0)
    throw std::runtime_error(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
}

size_t CsvWriter::open_append(const std::string& path, const std::vector<std::string>& header,
                              double keep_until_t, double* last_kept_t) {
  close();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) || std::filesystem::file_size(path, ec) == 0) {
    open(path, header);
    return 0;
  }
  const auto lines = complete_lines(path);
  if (lines.empty() || split(lines[0]) != header)
    throw std::runtime_error(fmt::format("{}: header '{}' does not match the expected '{}'", path,
                                         lines.empty() ? "" : lines[0], join(header)));
  const double tol = 1e-9 * std::max(1.0, std::abs(keep_until_t));
  std::string kept = lines[0] + "\n";
  size_t n = 0;
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i]);
    double t;
    if (cells.size() != header.size() || !parse_double(cells[0], t))
      throw std::runtime_error(fmt::format("{}:{}: malformed row '{}'", path, i + 1, lines[i]));
    if (!(t <= keep_until_t + tol)) break;  // rows are in time order: everything after goes too
    kept += lines[i] + "\n";
    ++n;
    if (last_kept_t) *last_kept_t = t;
  }
  write_file_atomic(path, kept);  // truncation never loses the kept rows, even on a crash
  f_ = std::fopen(path.c_str(), "ab");
  if (!f_) throw std::runtime_error(fmt::format("cannot open {}: {}", path, std::strerror(errno)));
  path_ = path;
  header_ = header;
  return n;
}

void CsvWriter::row(const std::vector<double>& values) { rows({values}); }

void CsvWriter::rows(const std::vector<std::vector<double>>& block) {
  if (!f_) throw std::logic_error("CsvWriter::row on a closed writer");
  std::string text;
  for (const auto& values : block) {
    if (values.size() != header_.size())
      throw std::invalid_argument(
          fmt::format("{}: row of {} values for {} columns", path_, values.size(), header_.size()));
    for (size_t i = 0; i < values.size(); ++i) {
      if (i) text += ',';
      fmt::format_to(std::back_inserter(text), "{}", values[i]);  // shortest round-trip form
    }
    text += '\n';
  }
  if (text.empty()) return;
  const long before = std::ftell(f_);
  if (std::fputs(text.c_str(), f_) < 0 || std::fflush(f_) != 0) {
    const int err = errno;
    // No half row is left behind (disk full, file size limit): the file ends after the last
    // complete row, as before this call.
    if (before >= 0 && ftruncate(fileno(f_), before) == 0) {
      std::clearerr(f_);
      std::fseek(f_, before, SEEK_SET);
    }
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_, std::strerror(err)));
  }
}

void CsvWriter::close() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
}

CsvTable read_csv(const std::string& path) {
  const auto lines = complete_lines(path);
  CsvTable t;
  if (lines.empty()) return t;
  t.header = split(lines[0]);
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split(lines[i]);
    std::vector<double> row(cells.size());
    for (size_t c = 0; c < cells.size(); ++c)
      if (!parse_double(cells[c], row[c]))
        throw std::runtime_error(fmt::format("{}:{}: cannot parse '{}'", path, i + 1, cells[c]));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace gridsph
