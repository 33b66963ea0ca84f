#pragma once
// PNG files of what the view drew (stb_image_write from Debian's libstb).
#include <cstdint>
#include <string>
#include <vector>

namespace gridsph::view {

// rgb: w * h * 3 bytes, rows from the top. Written to path + ".tmp" and renamed; the folder is
// created. Throws std::runtime_error on failure.
void write_png(const std::string& path, int w, int h, const std::vector<uint8_t>& rgb);

}  // namespace gridsph::view
