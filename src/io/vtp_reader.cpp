#include "io/vtp_reader.hpp"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <vector>

namespace gridsph {
namespace {

struct ArrayTag {
  std::string type;
  int comps = 1;
  uint64_t offset = 0;
};

std::string attr(const std::string& tag, const std::string& key) {
  const std::string k = " " + key + "=\"";
  const auto b = tag.find(k);
  if (b == std::string::npos) return {};
  const auto e = tag.find('"', b + k.size());
  return e == std::string::npos ? std::string() : tag.substr(b + k.size(), e - b - k.size());
}

size_t type_size(const std::string& t) {
  if (t == "Float64" || t == "Int64" || t == "UInt64") return 8;
  if (t == "Float32" || t == "Int32" || t == "UInt32") return 4;
  if (t == "UInt8" || t == "Int8") return 1;
  return 0;
}

template <class T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// One value of element i of a block as double, whatever its stored type.
double value_at(const std::string& type, const char* data, size_t i) {
  if (type == "Float64") return load<double>(data + 8 * i);
  if (type == "Float32") return load<float>(data + 4 * i);
  if (type == "UInt32") return load<uint32_t>(data + 4 * i);
  if (type == "Int32") return load<int32_t>(data + 4 * i);
  if (type == "Int64") return double(load<int64_t>(data + 8 * i));
  if (type == "UInt64") return double(load<uint64_t>(data + 8 * i));
  if (type == "UInt8") return load<uint8_t>(data + i);
  if (type == "Int8") return load<int8_t>(data + i);
  return 0;
}

}  // namespace

Snapshot read_vtp(const std::string& path, int dim) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto fail = [&](const std::string& why) { return std::runtime_error(fmt::format("{}: {}", path, why)); };

  const auto app = buf.find("<AppendedData");
  if (buf.find("<VTKFile type=\"PolyData\"") == std::string::npos || app == std::string::npos)
    throw fail("not a VTK XML PolyData file with appended data");
  const std::string head = buf.substr(0, app);
  if (head.find("header_type=\"UInt64\"") == std::string::npos || head.find("LittleEndian") == std::string::npos)
    throw fail("expected header_type=\"UInt64\" and byte_order=\"LittleEndian\" (as gridsph writes)");
  const auto app_end = buf.find('>', app);
  if (app_end == std::string::npos || buf.substr(app, app_end - app).find("encoding=\"raw\"") == std::string::npos)
    throw fail("appended data is not raw");
  const auto underscore = buf.find('_', app_end);
  if (underscore == std::string::npos) throw fail("no '_' before the appended data");
  const size_t data0 = underscore + 1;

  const auto piece = head.find("<Piece");
  if (piece == std::string::npos) throw fail("no <Piece>");
  const size_t n = std::stoull(attr(head.substr(piece, head.find('>', piece) - piece), "NumberOfPoints"));

  std::map<std::string, ArrayTag> arrays;
  for (size_t p = head.find("<DataArray"); p != std::string::npos; p = head.find("<DataArray", p + 1)) {
    const std::string tag = head.substr(p, head.find('>', p) - p);
    ArrayTag a;
    a.type = attr(tag, "type");
    const std::string c = attr(tag, "NumberOfComponents");
    a.comps = c.empty() ? 1 : std::stoi(c);
    if (attr(tag, "format") != "appended") throw fail("array " + attr(tag, "Name") + " is not appended");
    a.offset = std::stoull(attr(tag, "offset"));
    arrays[attr(tag, "Name")] = a;
  }
  if (buf.find("</AppendedData>", data0) == std::string::npos || buf.rfind("</VTKFile>") == std::string::npos)
    throw fail("truncated (no </AppendedData> and </VTKFile> after the data)");
  for (const auto& [name, a] : arrays) {
    const size_t at = data0 + a.offset;
    if (at + 8 > buf.size() || at + 8 + load<uint64_t>(buf.data() + at) > buf.size())
      throw fail(fmt::format("array '{}' lies past the end of the file", name));
  }
  auto block = [&](const char* name, int comps, bool required) -> std::pair<const char*, const ArrayTag*> {
    const auto it = arrays.find(name);
    if (it == arrays.end()) {
      if (required) throw fail(fmt::format("no array '{}'", name));
      return {nullptr, nullptr};
    }
    const ArrayTag& a = it->second;
    if (a.comps != comps || type_size(a.type) == 0)
      throw fail(fmt::format("array '{}' has {} components of {}, expected {}", name, a.comps, a.type, comps));
    const size_t at = data0 + a.offset;
    if (at + 8 > buf.size()) throw fail(fmt::format("array '{}' lies past the end of the file", name));
    const uint64_t bytes = load<uint64_t>(buf.data() + at);
    if (bytes != uint64_t(n) * comps * type_size(a.type) || at + 8 + bytes > buf.size())
      throw fail(fmt::format("array '{}' is truncated or of the wrong size", name));
    return {buf.data() + at + 8, &a};
  };

  Snapshot s;
  s.dim = dim;
  s.pos.resize(3 * n);
  s.vel.assign(3 * n, 0.0);
  s.rho.assign(n, 0.0);
  s.p.assign(n, 0.0);
  s.id.resize(n);
  s.type.assign(n, 0);
  const auto [pts, pt] = block("Points", 3, true);
  for (size_t i = 0; i < 3 * n; ++i) s.pos[i] = value_at(pt->type, pts, i);
  if (const auto [d, a] = block("velocity", 3, false); d)
    for (size_t i = 0; i < 3 * n; ++i) s.vel[i] = value_at(a->type, d, i);
  if (const auto [d, a] = block("density", 1, false); d)
    for (size_t i = 0; i < n; ++i) s.rho[i] = value_at(a->type, d, i);
  if (const auto [d, a] = block("pressure", 1, false); d)
    for (size_t i = 0; i < n; ++i) s.p[i] = value_at(a->type, d, i);
  if (const auto [d, a] = block("type", 1, false); d)
    for (size_t i = 0; i < n; ++i) s.type[i] = uint8_t(value_at(a->type, d, i));
  if (const auto [d, a] = block("id", 1, false); d) {
    for (size_t i = 0; i < n; ++i) s.id[i] = uint32_t(value_at(a->type, d, i));
  } else {
    for (size_t i = 0; i < n; ++i) s.id[i] = uint32_t(i);
  }
  // Fluid first, then boundary, as the writer lays them out.
  size_t nf = 0;
  while (nf < n && s.type[nf] == 0) ++nf;
  for (size_t i = nf; i < n; ++i)
    if (s.type[i] == 0) throw fail("fluid particles do not all come before the boundary particles");
  s.n_fluid = nf;
  s.n_boundary = n - nf;
  return s;
}

}  // namespace gridsph
