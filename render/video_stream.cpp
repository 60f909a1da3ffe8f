#include "render/video_stream.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "output/output_file.hpp"
#include "render/video.hpp"

extern char** environ;

namespace snake::render {

VideoStream::VideoStream(std::string out_path, int width, int height, double fps, int queue_depth)
    : out_path_(std::move(out_path)), width_(width), height_(height) {
  if (!ffmpeg_available()) throw std::runtime_error("ffmpeg is not installed (not found on PATH)");
  if (!(fps > 0.0) || width < 1 || height < 1)
    throw std::runtime_error("video: fps and the frame size must be > 0");
  std::string err;
  if (!io::reserve_temp_name(out_path_, ".mp4", tmp_, err) ||
      !io::reserve_temp_name(out_path_, ".log", log_, err))
    throw std::runtime_error(err);
  char size[48], rate[32];
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::snprintf(rate, sizeof rate, "%.9g", fps);
  // Odd sizes cannot be yuv420p: pad to even with one black row / column.
  std::vector<std::string> args = {"ffmpeg",
                                   "-nostdin",
                                   "-y",
                                   "-loglevel",
                                   "error",
                                   "-f",
                                   "rawvideo",
                                   "-pixel_format",
                                   "rgb24",
                                   "-video_size",
                                   size,
                                   "-framerate",
                                   rate,
                                   "-i",
                                   "pipe:0",
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v",
                                   "libx264",
                                   "-preset",
                                   kVideoPreset,
                                   "-tune",
                                   kVideoTune,
                                   "-crf",
                                   kVideoCrf,
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-movflags",
                                   "+faststart",
                                   tmp_};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int p[2];
  if (::pipe2(p, O_CLOEXEC) != 0) {
    abort();
    throw std::runtime_error(std::string("video: pipe failed: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, p[0], 0);
  posix_spawn_file_actions_addopen(&fa, 1, log_.c_str(), O_WRONLY | O_TRUNC, 0);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  const int rc = ::posix_spawnp(&pid_, "ffmpeg", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(p[0]);
  fd_ = p[1];
  if (rc != 0) {
    pid_ = -1;
    abort();
    throw std::runtime_error(std::string("could not start ffmpeg: ") + std::strerror(rc));
  }
  for (int k = 0; k < std::max(queue_depth, 1); ++k)
    free_.emplace_back(std::size_t(width) * std::size_t(height) * 3u);
  thread_ = std::thread([this] { worker(); });
}

VideoStream::~VideoStream() {
  if (!done_) abort();
}

void VideoStream::write(const std::vector<std::uint8_t>& rgb) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_free_.wait(lock, [&] { return !free_.empty() || broken_ || closing_; });
  if (broken_ || closing_ || rgb.size() != std::size_t(width_) * std::size_t(height_) * 3u) return;
  std::vector<std::uint8_t> buf = std::move(free_.back());
  free_.pop_back();
  lock.unlock();
  std::memcpy(buf.data(), rgb.data(), rgb.size());
  lock.lock();
  jobs_.push_back(std::move(buf));
  ++frames_;
  cv_jobs_.notify_one();
}

void VideoStream::worker() {
  // A write to a pipe whose reader died raises SIGPIPE in the writing thread: blocked here, the
  // write returns EPIPE instead of killing the process (the signal dies with the thread).
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  for (;;) {
    std::vector<std::uint8_t> buf;
    bool ok = true;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_jobs_.wait(lock, [&] { return !jobs_.empty() || closing_; });
      if (jobs_.empty()) return;
      buf = std::move(jobs_.front());
      jobs_.pop_front();
      ok = !broken_;
    }
    for (std::size_t done = 0; ok && done < buf.size();) {
      const ssize_t k = ::write(fd_, buf.data() + done, buf.size() - done);
      if (k > 0)
        done += std::size_t(k);
      else if (k < 0 && errno != EINTR)
        ok = false;
    }
    std::lock_guard<std::mutex> lock(mu_);
    if (!ok) broken_ = true;
    free_.push_back(std::move(buf));
    cv_free_.notify_one();
  }
}

bool VideoStream::finish(std::string& message, const std::atomic<bool>* stop) {
  namespace fs = std::filesystem;
  if (done_) {
    message = "video: finished twice";
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    closing_ = true;
    cv_jobs_.notify_all();
    cv_free_.notify_all();
  }
  // The worker sends what is queued (unless ffmpeg is gone: EPIPE), then the pipe is closed and
  // ffmpeg finishes the file. A stop request ends ffmpeg at once.
  bool interrupted = false;
  if (thread_.joinable()) {
    while (stop != nullptr && !stop->load()) {
      std::unique_lock<std::mutex> lock(mu_);
      if (jobs_.empty()) break;
      lock.unlock();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (stop != nullptr && stop->load()) ::kill(pid_, SIGTERM);  // unblocks the worker
    thread_.join();
  }
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_ || (r < 0 && errno != EINTR)) break;
    if (stop != nullptr && stop->load() && !interrupted) {
      interrupted = true;
      ::kill(pid_, SIGTERM);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  pid_ = -1;
  done_ = true;
  std::error_code ec;
  std::string log;
  {
    std::ifstream in(log_);
    std::ostringstream ss;
    ss << in.rdbuf();
    log = ss.str().substr(0, 4096);
  }
  fs::remove(log_, ec);
  while (!log.empty() && (log.back() == '\n' || log.back() == '\r')) log.pop_back();
  // A Ctrl-C reaches ffmpeg too (one process group): it then exits 255 just before our flag
  // is seen; either way it is an interruption, not an ffmpeg failure.
  if (interrupted || (stop != nullptr && stop->load())) {
    fs::remove(tmp_, ec);
    message = "interrupted while ffmpeg was encoding " + out_path_;
    return false;
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok || broken_) {
    fs::remove(tmp_, ec);
    message = "ffmpeg failed encoding " + out_path_ +
              (WIFEXITED(status) ? " (exit " + std::to_string(WEXITSTATUS(status)) + ")"
                                 : std::string(" (killed by a signal)")) +
              (log.empty() ? "" : ": " + log);
    return false;
  }
  if (frames_ == 0 || !fs::exists(tmp_, ec) || fs::file_size(tmp_, ec) == 0) {
    fs::remove(tmp_, ec);
    message = frames_ == 0 ? "no frames to encode" : "ffmpeg wrote no output for " + out_path_;
    return false;
  }
  if (!io::rename_into_place(tmp_, out_path_, message)) return false;
  message = "wrote " + out_path_;
  return true;
}

void VideoStream::abort() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closing_ = broken_ = true;
    jobs_.clear();
    cv_jobs_.notify_all();
    cv_free_.notify_all();
  }
  if (pid_ > 0) ::kill(pid_, SIGTERM);  // a worker blocked in write() then gets EPIPE
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (pid_ > 0) {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  done_ = true;
  std::error_code ec;
  if (!tmp_.empty()) std::filesystem::remove(tmp_, ec);
  if (!log_.empty()) std::filesystem::remove(log_, ec);
}

}  // namespace snake::render
