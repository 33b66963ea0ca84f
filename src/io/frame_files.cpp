#include "io/frame_files.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include "io/vtkhdf_reader.hpp"
#include "io/vtkhdf_writer.hpp"
#include "io/vtp_reader.hpp"

namespace fs = std::filesystem;

namespace gridsph {

std::vector<PvdWriter::Frame> run_frame_list(const std::string& dir) {
  std::vector<PvdWriter::Frame> out;
  const fs::path pvd = fs::path(dir) / "frames.pvd";
  if (fs::exists(pvd)) {
    const PvdWriter w = PvdWriter::load(pvd.string());
    for (auto f : w.frames()) {
      f.file = (fs::path(dir) / f.file).string();
      out.push_back(f);
    }
    return out;
  }
  VtkHdfSeries series((fs::path(dir) / "frames.hdf.series").string());
  series.load_until(std::numeric_limits<double>::infinity());
  for (const auto& f : series.frames()) out.push_back({f.time, (fs::path(dir) / f.name).string()});
  return out;
}

namespace {

bool ends_with(const std::string& s, const char* tail) {
  const size_t n = std::char_traits<char>::length(tail);
  return s.size() >= n && s.compare(s.size() - n, n, tail) == 0;
}

// A decomposed run's .pvtp: its pieces (Source="..."), each a .vtp beside it, as one snapshot,
// fluid then boundary, each by id (as one process writes them).
Snapshot read_pvtp(const std::string& path, int dim) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": no such file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<Snapshot> pieces;
  for (size_t at = text.find("Source=\""); at != std::string::npos; at = text.find("Source=\"", at)) {
    at += 8;
    const size_t end = text.find('"', at);
    if (end == std::string::npos) break;
    pieces.push_back(read_vtp((fs::path(path).parent_path() / text.substr(at, end - at)).string(), dim));
  }
  if (pieces.empty()) throw std::runtime_error(path + ": lists no piece");
  struct Row {
    int type;
    uint32_t id;
    const Snapshot* s;
    size_t k;
  };
  std::vector<Row> rows;
  for (const Snapshot& p : pieces)
    for (size_t k = 0; k < p.size(); ++k) rows.push_back({p.type[k], p.id[k], &p, k});
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.type != b.type ? a.type < b.type : a.id < b.id; });
  Snapshot o;
  o.dim = dim;
  for (const Row& r : rows) {
    for (int d = 0; d < 3; ++d) o.pos.push_back(r.s->pos[3 * r.k + d]), o.vel.push_back(r.s->vel[3 * r.k + d]);
    o.rho.push_back(r.s->rho[r.k]);
    o.p.push_back(r.s->p[r.k]);
    o.id.push_back(r.id);
    o.type.push_back(uint8_t(r.type));
    (r.type == 0 ? o.n_fluid : o.n_boundary)++;
  }
  return o;
}

}  // namespace

Snapshot read_frame(const std::string& path, int dim) {
  if (ends_with(path, ".hdf")) return read_vtkhdf(path, dim);
  if (ends_with(path, ".pvtp")) return read_pvtp(path, dim);
  return read_vtp(path, dim);
}

}  // namespace gridsph
