// PNG encoding with libdeflate: the whole image in one IDAT chunk, every row with filter
// type 0 (none), compression level 1. Measured on 1280x720 frames against libpng at level 1
// with the SUB filter: 7 ms and 309 KB against 15 ms and 353 KB (follow view), 4 ms and 97 KB
// against 11 ms and 117 KB (top view). Filters SUB, UP and Paeth were slower with libdeflate
// and no smaller on these images (large flat areas: raw pixels repeat at distance 3).
// Scratch buffers and the compressor live per thread, so a frame writer does not allocate.
#include <libdeflate.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "base/png_header.hpp"
#include "output/output_file.hpp"
#include "render/png.hpp"

namespace snake::render {
namespace {

struct Compressor {
  libdeflate_compressor* c = libdeflate_alloc_compressor(1);
  ~Compressor() {
    if (c) libdeflate_free_compressor(c);
  }
};

struct Scratch {
  Compressor deflate;
  std::vector<std::uint8_t> rows;   // filter byte + RGB row, for every row
  std::vector<std::uint8_t> bytes;  // the file, for write_png
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

void put32(std::uint8_t* p, std::uint32_t v) {
  p[0] = std::uint8_t(v >> 24);
  p[1] = std::uint8_t(v >> 16);
  p[2] = std::uint8_t(v >> 8);
  p[3] = std::uint8_t(v);
}

// Appends a chunk of `len` data bytes that are already in place after its 8-byte header at
// `at`; fills in the length and the CRC and returns the offset after the chunk.
std::size_t close_chunk(std::vector<std::uint8_t>& out, std::size_t at, std::size_t len) {
  put32(out.data() + at, std::uint32_t(len));
  const std::uint32_t crc = libdeflate_crc32(0, out.data() + at + 4, len + 4);
  put32(out.data() + at + 8 + len, crc);
  return at + 12 + len;
}

bool encode(int width, int height, const std::uint8_t* rgb, std::vector<std::uint8_t>& out,
            std::string& err) {
  if (width <= 0 || height <= 0) {
    err = "image size must be positive";
    return false;
  }
  Scratch& s = scratch();
  if (!s.deflate.c) {
    err = "libdeflate_alloc_compressor failed";
    return false;
  }
  const std::size_t stride = std::size_t(width) * 3u, H = std::size_t(height);
  s.rows.resize((stride + 1) * H);
  for (std::size_t y = 0; y < H; ++y) {
    std::uint8_t* r = s.rows.data() + y * (stride + 1);
    r[0] = 0;  // filter: none
    std::memcpy(r + 1, rgb + y * stride, stride);
  }
  const std::size_t bound = libdeflate_zlib_compress_bound(s.deflate.c, s.rows.size());
  if (bound > 0x7fffffffu) {
    err = "image too large for one PNG chunk";
    return false;
  }
  out.resize(8 + 25 + 12 + bound + 12);
  std::memcpy(out.data(), io::kPngSignature, 8);
  std::size_t at = 8;
  std::uint8_t* ihdr = out.data() + at;
  std::memcpy(ihdr + 4, "IHDR", 4);
  put32(ihdr + 8, std::uint32_t(width));
  put32(ihdr + 12, std::uint32_t(height));
  ihdr[16] = 8;                        // bits per sample
  ihdr[17] = 2;                        // colour type RGB
  ihdr[18] = ihdr[19] = ihdr[20] = 0;  // deflate, adaptive filtering, no interlace
  at = close_chunk(out, at, 13);
  std::memcpy(out.data() + at + 4, "IDAT", 4);
  const std::size_t z = libdeflate_zlib_compress(s.deflate.c, s.rows.data(), s.rows.size(),
                                                 out.data() + at + 8, bound);
  if (z == 0) {
    err = "deflate output did not fit";  // cannot happen with the bound
    return false;
  }
  at = close_chunk(out, at, z);
  std::memcpy(out.data() + at + 4, "IEND", 4);
  at = close_chunk(out, at, 0);
  out.resize(at);
  return true;
}

}  // namespace

bool encode_png(int width, int height, const std::uint8_t* rgb, std::vector<std::uint8_t>& out,
                std::string& err) {
  if (encode(width, height, rgb, out, err)) return true;
  err = "PNG: " + err;
  return false;
}

bool write_png(const std::string& path, int width, int height, const std::uint8_t* rgb,
               std::string& err) {
  std::vector<std::uint8_t>& bytes = scratch().bytes;
  if (!encode(width, height, rgb, bytes, err)) {
    err = path + ": " + err;
    return false;
  }
  // The one output-file scheme (output/output_file.hpp): unique temporary, no symlink followed.
  io::OutputFile f;
  if (!f.open(path, err)) return false;
  f.write(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return f.commit(err);
}

}  // namespace snake::render
