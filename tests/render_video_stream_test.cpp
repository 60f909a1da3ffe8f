// render/video_stream.hpp: frames piped into ffmpeg while they are made.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "render/video.hpp"
#include "render/video_stream.hpp"
#include "test_temp_dir.hpp"

namespace fs = std::filesystem;
using snake::render::VideoStream;
using snake::test::TempDir;

namespace {

std::vector<std::uint8_t> gradient(int w, int h, int k) {
  std::vector<std::uint8_t> rgb(std::size_t(w) * std::size_t(h) * 3u);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &rgb[3 * (std::size_t(y) * std::size_t(w) + std::size_t(x))];
      p[0] = std::uint8_t(4 * x + k), p[1] = std::uint8_t(5 * y), p[2] = std::uint8_t(7 * k);
    }
  return rgb;
}

int files_in(const fs::path& d) {
  return int(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
}

// PATH with a stand-in ffmpeg first, for the lifetime of the object.
struct FakeFfmpeg {
  std::string old;
  explicit FakeFfmpeg(const TempDir& d, const std::string& script) {
    fs::create_directories(d.path / "bin");
    const fs::path exe = d.path / "bin" / "ffmpeg";
    std::ofstream(exe) << script;
    fs::permissions(exe, fs::perms::owner_all);
    old = std::getenv("PATH") ? std::getenv("PATH") : "";
    ::setenv("PATH", ((d.path / "bin").string() + ":" + old).c_str(), 1);
  }
  ~FakeFfmpeg() { ::setenv("PATH", old.c_str(), 1); }
};

}  // namespace

TEST(VideoStream, EncodesFramesAsTheyComeAndLeavesOnlyTheVideo) {
  if (!snake::render::ffmpeg_available()) GTEST_SKIP() << "ffmpeg not on PATH";
  TempDir d("video_stream_");
  const std::string out = (d.path / "video.mp4").string();
  {
    VideoStream v(out, 65, 47, 25.0);  // odd sizes: padded to even
    for (int k = 0; k < 12; ++k) v.write(gradient(65, 47, k));
    EXPECT_EQ(v.frames(), 12);
    std::string msg;
    ASSERT_TRUE(v.finish(msg)) << msg;
  }
  std::ifstream in(out, std::ios::binary);
  const std::string mp4((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GT(mp4.size(), 100u);
  EXPECT_EQ(mp4.compare(4, 4, "ftyp"), 0);
  EXPECT_EQ(files_in(d.path), 1) << "temporaries or the log were left";
}

TEST(VideoStream, AbortedOrUnfinishedLeavesNothing) {
  if (!snake::render::ffmpeg_available()) GTEST_SKIP() << "ffmpeg not on PATH";
  TempDir d("video_stream_abort_");
  {
    VideoStream v((d.path / "video.mp4").string(), 32, 32, 10.0);
    v.write(gradient(32, 32, 1));
  }  // destroyed without finish()
  EXPECT_EQ(files_in(d.path), 0);
  std::atomic<bool> stop{true};
  VideoStream v((d.path / "video.mp4").string(), 32, 32, 10.0);
  v.write(gradient(32, 32, 1));
  std::string msg;
  EXPECT_FALSE(v.finish(msg, &stop));
  EXPECT_NE(msg.find("interrupted"), std::string::npos) << msg;
  EXPECT_EQ(files_in(d.path), 0);
}

// ffmpeg that fails at once: writing frames into the dead pipe must not kill the process
// (SIGPIPE), and finish() reports ffmpeg's exit code and message.
TEST(VideoStream, AnEncoderThatDiesIsAnErrorNotASigpipe) {
  TempDir d("video_stream_dead_");
  FakeFfmpeg fake(d, "#!/bin/sh\necho 'fake encoder: no such codec' >&2\nexit 3\n");
  const fs::path out_dir = d.path / "out";
  fs::create_directories(out_dir);
  VideoStream v((out_dir / "video.mp4").string(), 64, 48, 10.0);
  for (int k = 0; k < 40; ++k) v.write(gradient(64, 48, k));  // 368 KB: more than a pipe holds
  std::string msg;
  EXPECT_FALSE(v.finish(msg));
  EXPECT_NE(msg.find("exit 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such codec"), std::string::npos) << msg;
  EXPECT_EQ(files_in(out_dir), 0);
}
