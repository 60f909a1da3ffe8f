// PNG signature and IHDR.
#include "base/png_header.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>

namespace snake::io {

bool read_png_header(const std::string& path, PngHeader& header, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": no such file or cannot open it";
    return false;
  }
  // Signature (8), then the IHDR chunk: length (4, = 13), type (4), data (13), CRC (4).
  unsigned char b[33] = {};
  in.read(reinterpret_cast<char*>(b), sizeof b);
  auto be32 = [&](int at) {
    return std::uint32_t(b[at]) << 24 | std::uint32_t(b[at + 1]) << 16 |
           std::uint32_t(b[at + 2]) << 8 | std::uint32_t(b[at + 3]);
  };
  if (in.gcount() != std::streamsize(sizeof b) ||
      !std::equal(kPngSignature, kPngSignature + 8, b) || be32(8) != 13 || b[12] != 'I' ||
      b[13] != 'H' || b[14] != 'D' || b[15] != 'R') {
    error = path + ": not a PNG file";
    return false;
  }
  const std::uint32_t w = be32(16), h = be32(20);
  if (w == 0 || h == 0 || w > 0x7fffffffu || h > 0x7fffffffu) {
    error = path + ": PNG with a bad size " + std::to_string(w) + "x" + std::to_string(h);
    return false;
  }
  const int depth = b[24], colour = b[25];
  bool depth_ok = false;  // the allowed bit depths of each colour type (table 11.1)
  switch (colour) {
    case 0:
      depth_ok = depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16;
      break;
    case 3:
      depth_ok = depth == 1 || depth == 2 || depth == 4 || depth == 8;
      break;
    case 2:
    case 4:
    case 6:
      depth_ok = depth == 8 || depth == 16;
      break;
    default:
      break;
  }
  if (!depth_ok || b[26] != 0 || b[27] != 0 || b[28] > 1) {
    error = path + ": PNG header with a bad bit depth (" + std::to_string(depth) +
            "), colour type (" + std::to_string(colour) + "), compression, filter or interlace";
    return false;
  }
  header.width = int(w);
  header.height = int(h);
  header.bit_depth = depth;
  header.colour_type = colour;
  header.interlace = b[28];
  return true;
}

}  // namespace snake::io
