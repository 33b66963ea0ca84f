#pragma once
// Time series (gauges.csv and the like): one header line of column names, then one line of
// doubles per row, comma-separated, in the shortest form that reads back to the same double
// (fmt "{}"; NaN as "nan", infinities as "inf"/"-inf", which strtod reads back).
// Every row is flushed as written, so an interrupted run keeps everything it measured.
#include <cstdio>
#include <string>
#include <vector>

namespace gridsph {

class CsvWriter {
 public:
  CsvWriter() = default;
  ~CsvWriter();
  CsvWriter(CsvWriter&& o) noexcept;
  CsvWriter& operator=(CsvWriter&& o) noexcept;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Creates (or truncates) `path` and writes the header.
  void open(const std::string& path, const std::vector<std::string>& header);

  // Resumed runs: keeps the existing rows whose first column (t) <= keep_until_t (plus a
  // tolerance of 1e-9 * max(1, |keep_until_t|), since t is summed from time steps), drops the
  // rest and any incomplete last line (an interrupted write), then appends after them.
  // The file's header must equal `header` exactly (else std::runtime_error: the columns
  // changed, e.g. other probes). A missing or empty file behaves like open().
  // Returns the number of rows kept; last_kept_t (if given) gets the last kept row's t.
  size_t open_append(const std::string& path, const std::vector<std::string>& header, double keep_until_t,
                     double* last_kept_t = nullptr);

  // One row; its length must equal the header's (else std::invalid_argument).
  void row(const std::vector<double>& values);
  // Several rows written and flushed as one block (all or none of them reach the file).
  void rows(const std::vector<std::vector<double>>& block);

  void close();
  bool is_open() const { return f_ != nullptr; }
  const std::vector<std::string>& header() const { return header_; }

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  std::vector<std::string> header_;
};

// Reads a file written by CsvWriter: the header, and the complete rows as doubles.
// Throws std::runtime_error if it cannot be read or a row does not parse.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};
CsvTable read_csv(const std::string& path);

}  // namespace gridsph
