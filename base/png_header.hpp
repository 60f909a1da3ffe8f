// PNG headers: the signature and the IHDR chunk (PNG specification, ISO/IEC 15948, sections 5.2
// and 11.2.2). The one reader of PNG headers in the tree: the figures check their input frames
// with it, render/png.cpp checks a file with it before libpng decodes the pixels, and
// render/png_encode.cpp writes kPngSignature.
#pragma once

#include <string>

namespace snake::io {

/// The 8 bytes every PNG file starts with.
inline constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

/// The image header, IHDR: the first chunk, right after the signature.
struct PngHeader {
  int width = 0, height = 0;  // [px], 1 .. 2^31 - 1
  int bit_depth = 0;          // bits per sample: 1, 2, 4, 8 or 16 (as the colour type allows)
  int colour_type = 0;        // 0 grey, 2 RGB, 3 palette, 4 grey + alpha, 6 RGBA
  int interlace = 0;          // 0 none, 1 Adam7
};

/// Reads the signature and IHDR of the PNG file `path` (its first 33 bytes). False with
/// `error` naming the file when it cannot be opened, "is not a PNG file" (wrong signature,
/// shorter than a header, first chunk not a 13-byte IHDR), or has a bad size, bit depth,
/// colour type or interlace method.
bool read_png_header(const std::string& path, PngHeader& header, std::string& error);

}  // namespace snake::io
