// The one PNG header reader (base/png_header.hpp): the encoder's header reads back, and each
// way a header can be wrong is refused with a message naming the file.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "base/png_header.hpp"
#include "render/png.hpp"
#include "test_temp_dir.hpp"

namespace {

using snake::io::PngHeader;
using snake::io::read_png_header;

// Signature and a 13-byte IHDR for w x h (CRC not checked by the reader: zeros).
std::string header_bytes(std::uint32_t w, std::uint32_t h, int depth = 8, int colour = 2,
                         int interlace = 0, std::uint32_t length = 13) {
  std::string b(reinterpret_cast<const char*>(snake::io::kPngSignature), 8);
  auto put32 = [&b](std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) b += char((v >> s) & 0xFF);
  };
  put32(length);
  b += "IHDR";
  put32(w);
  put32(h);
  b += char(depth);
  b += char(colour);
  b += char(0);  // compression
  b += char(0);  // filter
  b += char(interlace);
  put32(0);  // CRC
  return b;
}

TEST(IoPngHeader, ReadsTheEncodersHeader) {
  snake::test::TempDir dir("snakesim_png_header_");
  const int w = 37, h = 5;
  std::vector<std::uint8_t> rgb(std::size_t(w) * h * 3, 200);
  std::string error;
  const std::string path = (dir.path / "a.png").string();
  ASSERT_TRUE(snake::render::write_png(path, w, h, rgb, error)) << error;
  PngHeader p;
  ASSERT_TRUE(read_png_header(path, p, error)) << error;
  EXPECT_EQ(p.width, 37);
  EXPECT_EQ(p.height, 5);
  EXPECT_EQ(p.bit_depth, 8);
  EXPECT_EQ(p.colour_type, 2);
  EXPECT_EQ(p.interlace, 0);
}

TEST(IoPngHeader, ReadsLargestAndOtherValidHeaders) {
  snake::test::TempDir dir("snakesim_png_header_");
  std::string error;
  PngHeader p;
  ASSERT_TRUE(
      read_png_header(dir.write("big.png", header_bytes(0x7fffffffu, 1, 16, 6, 1)), p, error))
      << error;
  EXPECT_EQ(p.width, 2147483647);
  EXPECT_EQ(p.height, 1);
  EXPECT_EQ(p.bit_depth, 16);
  EXPECT_EQ(p.colour_type, 6);
  EXPECT_EQ(p.interlace, 1);
  ASSERT_TRUE(read_png_header(dir.write("grey1.png", header_bytes(8, 9, 1, 0)), p, error)) << error;
  EXPECT_EQ(p.bit_depth, 1);
  ASSERT_TRUE(read_png_header(dir.write("pal4.png", header_bytes(8, 9, 4, 3)), p, error)) << error;
  EXPECT_EQ(p.colour_type, 3);
}

TEST(IoPngHeader, RefusesBadHeadersNamingTheFile) {
  snake::test::TempDir dir("snakesim_png_header_");
  struct Case {
    const char* name;
    std::string bytes;
    const char* message;
  };
  std::string bad_sig = header_bytes(4, 4);
  bad_sig[1] = 'Q';
  std::string bad_type = header_bytes(4, 4);
  bad_type[12] = 'X';
  const Case cases[] = {
      {"empty.png", "", "not a PNG file"},
      {"short.png", header_bytes(4, 4).substr(0, 32), "not a PNG file"},
      {"sig.png", bad_sig, "not a PNG file"},
      {"type.png", bad_type, "not a PNG file"},
      {"length.png", header_bytes(4, 4, 8, 2, 0, 12), "not a PNG file"},
      {"zero_w.png", header_bytes(0, 4), "bad size 0x4"},
      {"zero_h.png", header_bytes(4, 0), "bad size 4x0"},
      {"huge.png", header_bytes(0x80000000u, 4), "bad size 2147483648x4"},
      {"rgb4.png", header_bytes(4, 4, 4, 2), "bad bit depth (4), colour type (2)"},
      {"pal16.png", header_bytes(4, 4, 16, 3), "bad bit depth (16), colour type (3)"},
      {"colour5.png", header_bytes(4, 4, 8, 5), "colour type (5)"},
      {"interlace2.png", header_bytes(4, 4, 8, 2, 2), "interlace"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.write(c.name, c.bytes);
    PngHeader p;
    p.width = -7;
    std::string error;
    EXPECT_FALSE(read_png_header(path, p, error)) << c.name;
    EXPECT_NE(error.find(path + ": "), std::string::npos) << error;
    EXPECT_NE(error.find(c.message), std::string::npos) << c.name << ": " << error;
    EXPECT_EQ(p.width, -7) << c.name << ": the header is left as it was";
  }
  std::string error;
  PngHeader p;
  EXPECT_FALSE(read_png_header((dir.path / "missing.png").string(), p, error));
  EXPECT_NE(error.find("missing.png: no such file"), std::string::npos) << error;
}

}  // namespace
