// libpng encoding and decoding. libpng reports errors by longjmp: every function that calls
// setjmp keeps its state in a struct reached by pointer, so no local is clobbered.
#include "render/png.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace snake::render {
namespace {

struct ErrorSink {
  char message[256] = {0};
};

void on_error(png_structp p, png_const_charp msg) {
  auto* e = static_cast<ErrorSink*>(png_get_error_ptr(p));
  if (e) std::snprintf(e->message, sizeof e->message, "%s", msg);
  png_longjmp(p, 1);
}
void on_warning(png_structp, png_const_charp) {}

struct MemoryWriter {
  std::vector<std::uint8_t>* out;
};
void write_to_memory(png_structp p, png_bytep data, png_size_t len) {
  auto* w = static_cast<MemoryWriter*>(png_get_io_ptr(p));
  w->out->insert(w->out->end(), data, data + len);
}
void flush_nothing(png_structp) {}

struct EncodeJob {
  int width = 0, height = 0;
  const std::uint8_t* rgb = nullptr;
  std::FILE* file = nullptr;           // either a file ...
  MemoryWriter* memory = nullptr;      // ... or memory
  ErrorSink sink;
};

// Returns true on success. All state lives in *job (setjmp-safe).
bool encode(EncodeJob* job) {
  png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, &job->sink, on_error, on_warning);
  if (!p) {
    std::snprintf(job->sink.message, sizeof job->sink.message, "png_create_write_struct failed");
    return false;
  }
  png_infop info = png_create_info_struct(p);
  if (!info) {
    png_destroy_write_struct(&p, nullptr);
    std::snprintf(job->sink.message, sizeof job->sink.message, "png_create_info_struct failed");
    return false;
  }
  if (setjmp(png_jmpbuf(p))) {
    png_destroy_write_struct(&p, &info);
    return false;
  }
  if (job->file) png_init_io(p, job->file);
  else png_set_write_fn(p, job->memory, write_to_memory, flush_nothing);
  png_set_compression_level(p, 1);
  png_set_filter(p, 0, PNG_FILTER_SUB);
  // A bigger zlib buffer: fewer write calls. (Z_RLE was measured: ~5% less CPU, 20% bigger files.)
  png_set_compression_buffer_size(p, 1u << 17);
  png_set_IHDR(p, info, png_uint_32(job->width), png_uint_32(job->height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(p, info);
  const std::size_t stride = std::size_t(job->width) * 3u;
  for (int y = 0; y < job->height; ++y)
    png_write_row(p, const_cast<png_bytep>(job->rgb + std::size_t(y) * stride));
  png_write_end(p, nullptr);
  png_destroy_write_struct(&p, &info);
  return true;
}

struct DecodeJob {
  std::FILE* file = nullptr;
  int width = 0, height = 0;
  std::vector<std::uint8_t>* rgb = nullptr;
  ErrorSink sink;
};

bool decode(DecodeJob* job) {
  png_structp p = png_create_read_struct(PNG_LIBPNG_VER_STRING, &job->sink, on_error, on_warning);
  if (!p) return false;
  png_infop info = png_create_info_struct(p);
  if (!info) {
    png_destroy_read_struct(&p, nullptr, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(p))) {
    png_destroy_read_struct(&p, &info, nullptr);
    return false;
  }
  png_init_io(p, job->file);
  png_read_info(p, info);
  png_set_expand(p);
  png_set_strip_16(p);
  png_set_strip_alpha(p);
  png_set_gray_to_rgb(p);
  png_read_update_info(p, info);
  job->width = int(png_get_image_width(p, info));
  job->height = int(png_get_image_height(p, info));
  const std::size_t stride = png_get_rowbytes(p, info);
  if (stride != std::size_t(job->width) * 3u) png_error(p, "unexpected row size after conversion");
  job->rgb->assign(stride * std::size_t(job->height), 0);
  for (int y = 0; y < job->height; ++y) png_read_row(p, job->rgb->data() + std::size_t(y) * stride, nullptr);
  png_read_end(p, nullptr);
  png_destroy_read_struct(&p, &info, nullptr);
  return true;
}

bool check_size(int width, int height, std::string& err, const std::string& what) {
  if (width <= 0 || height <= 0) {
    err = what + ": image size must be positive";
    return false;
  }
  return true;
}

}  // namespace

bool encode_png(int width, int height, const std::uint8_t* rgb, std::vector<std::uint8_t>& out,
                std::string& err) {
  if (!check_size(width, height, err, "PNG")) return false;
  out.clear();
  MemoryWriter mw{&out};
  EncodeJob job;
  job.width = width;
  job.height = height;
  job.rgb = rgb;
  job.memory = &mw;
  if (!encode(&job)) {
    err = std::string("PNG encoding failed: ") + job.sink.message;
    return false;
  }
  return true;
}

bool write_png(const std::string& path, int width, int height, const std::uint8_t* rgb,
               std::string& err) {
  if (!check_size(width, height, err, path)) return false;
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    err = path + ": cannot open for writing: " + std::strerror(errno);
    return false;
  }
  EncodeJob job;
  job.width = width;
  job.height = height;
  job.rgb = rgb;
  job.file = f;
  bool ok = encode(&job);
  if (!ok) err = path + ": PNG encoding failed: " + job.sink.message;
  if (std::fclose(f) != 0 && ok) {
    err = path + ": write failed: " + std::strerror(errno);
    ok = false;
  }
  if (ok && std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = path + ": rename from .tmp failed: " + std::strerror(errno);
    ok = false;
  }
  if (!ok) std::remove(tmp.c_str());
  return ok;
}

bool read_png(const std::string& path, int& width, int& height, std::vector<std::uint8_t>& rgb,
              std::string& err) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    err = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  unsigned char sig[8] = {0};
  if (std::fread(sig, 1, 8, f) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    std::fclose(f);
    err = path + ": not a PNG file";
    return false;
  }
  std::rewind(f);
  DecodeJob job;
  job.file = f;
  job.rgb = &rgb;
  const bool ok = decode(&job);
  std::fclose(f);
  if (!ok) {
    err = path + ": PNG decoding failed: " + job.sink.message;
    return false;
  }
  width = job.width;
  height = job.height;
  return true;
}

}  // namespace snake::render
