// The libdeflate PNG writer: odd sizes round-trip through libpng exactly, encode_png gives the
// bytes write_png writes, and bad sizes are refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "render/png.hpp"

namespace {

namespace fs = std::filesystem;
using namespace snake::render;

std::vector<std::uint8_t> pattern(int w, int h) {
  std::vector<std::uint8_t> rgb(std::size_t(w) * std::size_t(h) * 3u);
  for (std::size_t i = 0; i < rgb.size(); ++i)
    rgb[i] = std::uint8_t((i * 31 + (i / 7) * (i / 13)) & 0xFF);
  return rgb;
}

TEST(RenderPng, OddSizesRoundTripAndMatchEncode) {
  const fs::path d =
      fs::temp_directory_path() / ("snakesim_render_png_" + std::to_string(::getpid()));
  fs::create_directories(d);
  for (const auto& [w, h] :
       {std::pair{1, 1}, std::pair{3, 7}, std::pair{333, 2}, std::pair{1280, 720}}) {
    const std::vector<std::uint8_t> rgb = pattern(w, h);
    const std::string path =
        (d / ("p" + std::to_string(w) + "x" + std::to_string(h) + ".png")).string();
    std::string err;
    ASSERT_TRUE(write_png(path, w, h, rgb, err)) << err;
    int rw = 0, rh = 0;
    std::vector<std::uint8_t> back;
    ASSERT_TRUE(read_png(path, rw, rh, back, err)) << err;
    EXPECT_EQ(rw, w);
    EXPECT_EQ(rh, h);
    EXPECT_TRUE(back == rgb) << w << "x" << h;
    std::vector<std::uint8_t> mem;
    ASSERT_TRUE(encode_png(w, h, rgb.data(), mem, err)) << err;
    std::ifstream f(path, std::ios::binary);
    const std::vector<std::uint8_t> file((std::istreambuf_iterator<char>(f)),
                                         std::istreambuf_iterator<char>());
    EXPECT_TRUE(mem == file);
  }
  fs::remove_all(d);
}

TEST(RenderPng, FlatFrameCompresses) {
  const std::vector<std::uint8_t> grey(1280u * 720u * 3u, 200);
  std::vector<std::uint8_t> png;
  std::string err;
  ASSERT_TRUE(encode_png(1280, 720, grey.data(), png, err)) << err;
  EXPECT_LT(png.size(), 20000u);
}

TEST(RenderPng, RefusesEmptyImages) {
  std::vector<std::uint8_t> png;
  std::string err;
  EXPECT_FALSE(encode_png(0, 5, nullptr, png, err));
  EXPECT_NE(err.find("size"), std::string::npos) << err;
}

}  // namespace

namespace {

// read_png checks the file with the one header reader (base/png_header.hpp) before decoding.
TEST(RenderPng, ReadRefusesNonPngThroughTheHeaderReader) {
  const fs::path d =
      fs::temp_directory_path() / ("snakesim_render_png_bad_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string path = (d / "text.png").string();
  std::ofstream(path, std::ios::binary) << "this is not a PNG file, but it is longer than 33 bytes";
  int w = -1, h = -1;
  std::vector<std::uint8_t> rgb{1, 2, 3};
  std::string err;
  EXPECT_FALSE(read_png(path, w, h, rgb, err));
  EXPECT_EQ(err, path + ": not a PNG file");
  EXPECT_EQ(w, -1);
  EXPECT_EQ(rgb.size(), 3u);
  EXPECT_FALSE(read_png((d / "missing.png").string(), w, h, rgb, err));
  EXPECT_NE(err.find("missing.png: no such file"), std::string::npos) << err;
  fs::remove_all(d);
}

}  // namespace
