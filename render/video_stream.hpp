// MP4 encoded while the run goes on: raw RGB frames through a pipe into ffmpeg (libx264,
// yuv420p, faststart), written by a worker thread so that the run never waits for the encoder
// unless it falls `queue_depth` frames behind. No PNG round trip: ffmpeg reads the rendered
// bytes as they are (`-f rawvideo -pixel_format rgb24`).
#pragma once

#include <sys/types.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace snake::render {

/// The x264 settings of --video (ffmpeg's CPU seconds for 151 raw frames of 1280x720, the
/// paper's follow view, measured on a loaded 2-core machine; file size for 5 s): veryfast from
/// PNG files, the old way, 3.1 s (0.74 MB); raw veryfast 2.3 s; superfast 1.8 s (1.6 MB);
/// ultrafast with tune zerolatency (no B-frames, no lookahead) and crf 23 1.2 s (3.6 MB),
/// about what writing the PNG files costs. Chosen: the last.
inline constexpr const char* kVideoPreset = "ultrafast";
inline constexpr const char* kVideoTune = "zerolatency";
inline constexpr const char* kVideoCrf = "23";

class VideoStream {
 public:
  /// Starts ffmpeg writing a reserved temporary beside `out_path` ("<out_path>.tmp-...mp4",
  /// renamed by finish()). Throws std::runtime_error naming what failed (ffmpeg missing, the
  /// temporary, the pipe, the spawn).
  VideoStream(std::string out_path, int width, int height, double fps, int queue_depth = 4);
  /// Without finish(): ffmpeg is stopped and the temporary removed.
  ~VideoStream();
  VideoStream(const VideoStream&) = delete;
  VideoStream& operator=(const VideoStream&) = delete;

  /// Queues a copy of one frame (width*height*3 bytes, top row first). Blocks while
  /// `queue_depth` frames wait for the encoder. Frames after a failure are dropped.
  void write(const std::vector<std::uint8_t>& rgb);

  /// Sends the last frames, closes the pipe, waits for ffmpeg and renames the temporary to
  /// out_path. False with `message` saying why: ffmpeg's own error, or "interrupted" when
  /// `stop` is set while waiting (ffmpeg is then stopped, no video is left).
  bool finish(std::string& message, const std::atomic<bool>* stop = nullptr);
  /// Stops ffmpeg and removes the temporary (what the destructor does before finish()).
  void abort();

  int frames() const { return frames_; }

 private:
  void worker();
  std::string out_path_, tmp_, log_;
  int width_, height_;
  pid_t pid_ = -1;
  int fd_ = -1;  // the write end of ffmpeg's stdin
  int frames_ = 0;
  std::mutex mu_;
  std::condition_variable cv_jobs_, cv_free_;
  std::deque<std::vector<std::uint8_t>> jobs_;
  std::vector<std::vector<std::uint8_t>> free_;
  bool closing_ = false, broken_ = false, done_ = false;
  std::thread thread_;
};

}  // namespace snake::render
