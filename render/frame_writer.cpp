#include "render/frame_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "render/png.hpp"

namespace snake::render {

namespace {
bool write_frame_png(const std::string& path, int width, int height,
                     const std::vector<std::uint8_t>& rgb, std::string& err) {
  return write_png(path, width, height, rgb, err);
}
}  // namespace

FrameWriter::FrameWriter(std::string frames_dir, int width, int height, int queue_depth,
                         Encoder encode)
    : dir_(std::move(frames_dir)),
      width_(width),
      height_(height),
      encode_(encode != nullptr ? encode : &write_frame_png) {
  if (width <= 0 || height <= 0)
    throw std::runtime_error("FrameWriter: frame size must be positive");
  std::error_code ec;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(dir_, ec)))
    throw std::runtime_error(dir_ + ": is a symbolic link; frames are never written through one");
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw std::runtime_error(dir_ + ": cannot create the frames directory" +
                             (ec ? ": " + ec.message() : ""));
  const int depth = std::max(1, queue_depth);
  for (int i = 0; i < depth; ++i) free_.emplace_back();
  thread_ = std::thread([this] {
    try {
      worker();
    } catch (...) {  // e.g. bad_alloc building an error message: stop, never terminate
      std::lock_guard<std::mutex> lock(mu_);
      ok_ = false;
      ++failures_;
      stop_ = true;
      worker_dead_ = true;
      cv_free_.notify_all();
    }
  });
}

FrameWriter::~FrameWriter() {
  std::string err;
  finish(err);
}

std::string FrameWriter::frame_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%05d.png", index);
  return buf;
}

std::vector<std::uint8_t> FrameWriter::acquire() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_free_.wait(lock, [this] { return !free_.empty() || worker_dead_; });
  if (free_.empty()) throw std::runtime_error(dir_ + ": the PNG writer thread stopped");
  std::vector<std::uint8_t> b = std::move(free_.back());
  free_.pop_back();
  return b;
}

void FrameWriter::submit(std::vector<std::uint8_t>&& rgb) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (stop_) {  // finished already: drop the frame but keep the buffer count
      ok_ = false;
      ++failures_;
      if (failures_ <= 3) errors_ += "frame submitted after finish()\n";
      free_.push_back(std::move(rgb));
      cv_free_.notify_one();
      return;
    }
    jobs_.push_back(Job{next_index_++, std::move(rgb)});
  }
  cv_jobs_.notify_one();
}

void FrameWriter::write(const std::vector<std::uint8_t>& rgb) {
  std::vector<std::uint8_t> b = acquire();
  b.assign(rgb.begin(), rgb.end());
  submit(std::move(b));
}

void FrameWriter::worker() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_jobs_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stop_ and drained
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    std::string err;
    const bool ok = write_job(job, err);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!ok) {
        ok_ = false;
        if (++failures_ <= 3)
          errors_ += (err.empty() ? frame_name(job.index) + ": unknown error" : err) + "\n";
      }
      free_.push_back(std::move(job.rgb));
    }
    cv_free_.notify_one();
  }
}

bool FrameWriter::write_job(const Job& job, std::string& err) noexcept {
  // Nothing may escape the thread (std::terminate): a bad_alloc anywhere in a frame's work
  // (its path, its message, the encoder) is a failed frame like any other, and the writer goes
  // on with the next one.
  try {
    const std::string path = (std::filesystem::path(dir_) / frame_name(job.index)).string();
    const std::size_t expected = std::size_t(width_) * std::size_t(height_) * 3u;
    if (job.rgb.size() != expected) {
      err = path + ": frame buffer has " + std::to_string(job.rgb.size()) + " bytes, expected " +
            std::to_string(expected);
      return false;
    }
    try {
      return encode_(path, width_, height_, job.rgb, err);
    } catch (const std::exception& e) {
      err = path + ": " + e.what();
    }
    return false;
  } catch (...) {  // not a std::exception, or even the message could not be built
    err.clear();
  }
  return false;
}

bool FrameWriter::finish(std::string& err) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!finished_) {
      finished_ = true;
      stop_ = true;
    }
  }
  cv_jobs_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mu_);
  if (!ok_) {
    err = errors_;
    if (failures_ > 3) err += "... and " + std::to_string(failures_ - 3) + " more frame errors\n";
    if (!err.empty() && err.back() == '\n') err.pop_back();
  }
  return ok_;
}

}  // namespace snake::render
