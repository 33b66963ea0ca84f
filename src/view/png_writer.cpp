#include "view/png_writer.hpp"

#include <stb_image_write.h>

#include <filesystem>
#include <stdexcept>

namespace gridsph::view {

void write_png(const std::string& path, int w, int h, const std::vector<uint8_t>& rgb) {
  if (rgb.size() != size_t(w) * size_t(h) * 3) throw std::invalid_argument("write_png: wrong pixel count");
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  const std::string tmp = path + ".tmp";
  if (!stbi_write_png(tmp.c_str(), w, h, 3, rgb.data(), w * 3)) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path);
  }
  fs::rename(tmp, p);
}

}  // namespace gridsph::view
