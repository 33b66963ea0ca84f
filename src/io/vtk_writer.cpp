#include "io/vtk_writer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace gridsph {

// The raw appended bytes are the host's; we declare LittleEndian, so refuse anything else.
static_assert(std::endian::native == std::endian::little, "write_vtp assumes a little-endian host");

namespace {

struct ArrayDesc {
  std::string name;  // XML-escaped where it comes from the user
  const char* type;
  int comps;
  uint64_t bytes;  // payload size, without the UInt64 length header
};

// XML attribute values: the frame names are user-controlled (case name).
std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      default: r += c;
    }
  }
  return r;
}

std::string xml_unescape(const std::string& s) {
  std::string r;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '&') {
      static const std::pair<const char*, char> ents[] = {
          {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
      bool hit = false;
      for (auto& [e, c] : ents) {
        const std::string es(e);
        if (s.compare(i, es.size(), es) == 0) {
          r += c;
          i += es.size() - 1;
          hit = true;
          break;
        }
      }
      if (hit) continue;
    }
    r += s[i];
  }
  return r;
}

// Streams one appended block (UInt64 byte count, then the data) through a bounded buffer, so a
// frame of millions of particles needs no full second copy in memory.
template <class Out, class F>
void write_block(AtomicFile& f, size_t n, F value_of) {
  const uint64_t bytes = uint64_t(n) * sizeof(Out);
  f.write(&bytes, sizeof bytes);
  std::vector<Out> buf;
  buf.reserve(std::min<size_t>(n, 1 << 16));
  for (size_t i = 0; i < n; ++i) {
    buf.push_back(value_of(i));
    if (buf.size() == buf.capacity()) {
      f.write(buf.data(), buf.size() * sizeof(Out));
      buf.clear();
    }
  }
  f.write(buf.data(), buf.size() * sizeof(Out));
}

// The XML of a point cloud of n points up to its appended data: `point_data` as the PointData
// arrays (opening with `point_data_attrs`), then the points and one vertex per point, every block
// appended in that order (offsets cumulative, each with its 8-byte length header).
std::string points_header(size_t n, const char* point_data_attrs, const std::vector<ArrayDesc>& point_data) {
  uint64_t off = 0;
  std::string xml;
  auto array_tag = [&](const ArrayDesc& a) {
    std::string comps = a.comps > 1 ? fmt::format(" NumberOfComponents=\"{}\"", a.comps) : "";
    xml += fmt::format("        <DataArray type=\"{}\" Name=\"{}\"{} format=\"appended\" offset=\"{}\"/>\n",
                       a.type, a.name, comps, off);
    off += 8 + a.bytes;
  };
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  xml += "  <PolyData>\n";
  xml += fmt::format(
      "    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"0\">\n", n);
  xml += fmt::format("      <PointData{}>\n", point_data_attrs);
  for (const auto& a : point_data) array_tag(a);
  xml += "      </PointData>\n      <Points>\n";
  array_tag({"Points", "Float64", 3, 24 * n});
  xml += "      </Points>\n      <Verts>\n";
  array_tag({"connectivity", "Int64", 1, 8 * n});
  array_tag({"offsets", "Int64", 1, 8 * n});
  xml += "      </Verts>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  return xml;
}

// After the PointData blocks: the points (3 n values of pos), the vertices and the closing tags.
void write_points_tail(AtomicFile& f, size_t n, const double* pos) {
  write_block<double>(f, 3 * n, [&](size_t i) { return pos[i]; });
  write_block<int64_t>(f, n, [](size_t i) { return int64_t(i); });
  write_block<int64_t>(f, n, [](size_t i) { return int64_t(i + 1); });
  f.write("\n  </AppendedData>\n</VTKFile>\n");
}

}  // namespace

void write_vtp(const std::string& path, const Snapshot& s) {
  const size_t n = s.size();  // this process's particles (a snapshot's ghosts, after them, are not written)
  if (s.pos.size() < 3 * n || s.vel.size() < 3 * n || s.rho.size() < n || s.p.size() < n || s.id.size() < n ||
      s.type.size() < n)
    throw std::runtime_error(fmt::format("write_vtp {}: snapshot arrays do not match {} particles", path, n));
  // Order of the blocks in the appended section.
  const std::vector<ArrayDesc> pd = {{"velocity", "Float64", 3, 24 * n}, {"density", "Float64", 1, 8 * n},
                                     {"pressure", "Float64", 1, 8 * n},  {"type", "UInt8", 1, 1 * n},
                                     {"id", "UInt32", 1, 4 * n},         {"speed", "Float64", 1, 8 * n}};
  AtomicFile f(path);
  f.write(points_header(n, " Scalars=\"density\" Vectors=\"velocity\"", pd));
  write_block<double>(f, 3 * n, [&](size_t i) { return s.vel[i]; });
  write_block<double>(f, n, [&](size_t i) { return s.rho[i]; });
  write_block<double>(f, n, [&](size_t i) { return s.p[i]; });
  write_block<uint8_t>(f, n, [&](size_t i) { return s.type[i]; });
  write_block<uint32_t>(f, n, [&](size_t i) { return s.id[i]; });
  write_block<double>(f, n, [&](size_t i) { return s.speed(i); });
  write_points_tail(f, n, s.pos.data());
  f.commit();
}

void write_points_vtp(const std::string& path, const std::vector<double>& pos3, const std::vector<PointArray>& arrays) {
  const size_t n = pos3.size() / 3;
  std::vector<ArrayDesc> pd;
  for (const auto& a : arrays) {
    if (a.values.size() != size_t(a.comps) * n)
      throw std::runtime_error(fmt::format("write_points_vtp {}: the array '{}' does not match {} points", path,
                                           a.name, n));
    pd.push_back({xml_escape(a.name), "Float64", a.comps, 8 * a.values.size()});
  }
  AtomicFile f(path);
  f.write(points_header(n, "", pd));
  for (const auto& a : arrays) write_block<double>(f, a.values.size(), [&](size_t i) { return a.values[i]; });
  write_points_tail(f, n, pos3.data());
  f.commit();
}

void write_pvtp(const std::string& path, const std::vector<std::string>& pieces) {
  std::string xml = "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"PPolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  xml += "  <PPolyData GhostLevel=\"0\">\n";
  xml += "    <PPointData Scalars=\"density\" Vectors=\"velocity\">\n";
  const ArrayDesc pd[] = {{"velocity", "Float64", 3, 0}, {"density", "Float64", 1, 0}, {"pressure", "Float64", 1, 0},
                          {"type", "UInt8", 1, 0},       {"id", "UInt32", 1, 0},       {"speed", "Float64", 1, 0}};
  for (const auto& a : pd)
    xml += fmt::format("      <PDataArray type=\"{}\" Name=\"{}\"{}/>\n", a.type, a.name,
                       a.comps > 1 ? fmt::format(" NumberOfComponents=\"{}\"", a.comps) : std::string());
  xml += "    </PPointData>\n    <PPoints>\n      <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n";
  xml += "    </PPoints>\n";
  for (const auto& p : pieces) xml += fmt::format("    <Piece Source=\"{}\"/>\n", xml_escape(p));
  xml += "  </PPolyData>\n</VTKFile>\n";
  write_file_atomic(path, xml);
}

// ---- PvdWriter ------------------------------------------------------------------------------

PvdWriter::PvdWriter(std::string pvd_path) : path_(std::move(pvd_path)) {}

void PvdWriter::add(double time, const std::string& relative_vtp_name) {
  frames_.push_back({time, relative_vtp_name});
}

void PvdWriter::write() const {
  std::string xml = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                    "  <Collection>\n";
  for (const auto& fr : frames_)  // 17 significant digits: times round-trip exactly
    xml += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", fr.time,
                       xml_escape(fr.file));
  xml += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(path_, xml);
}

PvdWriter PvdWriter::load(const std::string& pvd_path) {
  std::ifstream in(pvd_path);
  if (!in) throw std::runtime_error("cannot read " + pvd_path);
  PvdWriter w(pvd_path);
  bool collection = false;
  auto attr = [](const std::string& line, const std::string& key, std::string& out) {
    const std::string k = " " + key + "=\"";
    auto b = line.find(k);
    if (b == std::string::npos) return false;
    b += k.size();
    auto e = line.find('"', b);
    if (e == std::string::npos) return false;
    out = xml_unescape(line.substr(b, e - b));
    return true;
  };
  for (std::string line; std::getline(in, line);) {
    if (line.find("<Collection") != std::string::npos) collection = true;
    if (line.find("<DataSet") == std::string::npos) continue;
    std::string ts, file;
    if (!attr(line, "timestep", ts) || !attr(line, "file", file))
      throw std::runtime_error("malformed DataSet line in " + pvd_path + ": " + line);
    char* end = nullptr;
    const double t = std::strtod(ts.c_str(), &end);
    if (ts.empty() || *end != '\0') throw std::runtime_error("bad timestep '" + ts + "' in " + pvd_path);
    w.frames_.push_back({t, file});
  }
  if (!collection) throw std::runtime_error(pvd_path + " is not a .pvd collection");
  return w;
}

void PvdWriter::truncate_after(double t) {
  const double tol = 1e-12 * std::max(1.0, std::abs(t));
  std::erase_if(frames_, [&](const Frame& f) { return !(f.time <= t + tol); });
}

}  // namespace gridsph
