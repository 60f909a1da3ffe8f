// PNG files of RGB8 images (top row first): written with libdeflate (level 1, no row filter;
// about 7 ms for a 1280x720 frame), read with libpng.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace snake::render {

/// Encodes `rgb` (width*height*3 bytes, top row first) into PNG bytes in `out`.
bool encode_png(int width, int height, const std::uint8_t* rgb, std::vector<std::uint8_t>& out,
                std::string& err);

/// Writes `path` through io::OutputFile (a unique temporary, renamed when complete), so no
/// half-written file is ever left under the final name. On failure returns false, sets `err`
/// (naming the file) and removes the temporary.
bool write_png(const std::string& path, int width, int height, const std::uint8_t* rgb,
               std::string& err);
inline bool write_png(const std::string& path, int width, int height,
                      const std::vector<std::uint8_t>& rgb, std::string& err) {
  if (rgb.size() != std::size_t(width) * std::size_t(height) * 3u) {
    err = path + ": image buffer has the wrong size";
    return false;
  }
  return write_png(path, width, height, rgb.data(), err);
}

/// Reads a PNG as RGB8, top row first (palette, grey and 16-bit inputs are converted; alpha is
/// dropped). For tests and tools.
bool read_png(const std::string& path, int& width, int& height, std::vector<std::uint8_t>& rgb,
              std::string& err);

}  // namespace snake::render
