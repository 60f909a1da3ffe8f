// PNG decoding with libpng (encoding is in png_encode.cpp). libpng reports errors by longjmp:
// the function that calls setjmp keeps its state in a struct reached by pointer, so no local
// is clobbered.
#include "render/png.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "base/png_header.hpp"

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
  for (int y = 0; y < job->height; ++y)
    png_read_row(p, job->rgb->data() + std::size_t(y) * stride, nullptr);
  png_read_end(p, nullptr);
  png_destroy_read_struct(&p, &info, nullptr);
  return true;
}

}  // namespace

bool read_png(const std::string& path, int& width, int& height, std::vector<std::uint8_t>& rgb,
              std::string& err) {
  io::PngHeader header;  // the signature and IHDR are checked by the one header reader
  if (!io::read_png_header(path, header, err)) return false;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    err = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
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
