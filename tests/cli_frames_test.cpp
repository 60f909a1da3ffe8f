// End to end: `snakesim run --frames` writes PNGs of the requested size, and --video an mp4
// when ffmpeg is on PATH (tests/support/cli.hpp spawns the built snakesim).
#include "base/png_header.hpp"
#include "tests/support/cli.hpp"

namespace {

using namespace snake::test::cli;
namespace fs = std::filesystem;
using nlohmann::json;

// ---- run: frames and video ---------------------------------------------------------------

struct PngInfo {
  bool ok = false;
  uint32_t width = 0, height = 0;
  int bit_depth = 0, colour_type = 0;
};

PngInfo png_info(const std::string& path) {
  snake::io::PngHeader h;
  std::string error;
  PngInfo info;
  info.ok = snake::io::read_png_header(path, h, error);
  info.width = static_cast<uint32_t>(h.width);
  info.height = static_cast<uint32_t>(h.height);
  info.bit_depth = h.bit_depth;
  info.colour_type = h.colour_type;
  return info;
}

// Under LeakSanitizer (the CI's ASan build) Mesa's libOSMesa leaks ~480 bytes of its own
// allocations (from OSMesaMakeCurrent) although render/ destroys its context; that is Mesa's,
// so the frame runs suppress leaks whose stacks are inside libOSMesa, and nothing else.
std::vector<std::string> osmesa_leak_env(const TempDir& dir) {
  const std::string supp = dir.write("lsan.supp", "leak:libOSMesa.so\n");
  return {"LSAN_OPTIONS=suppressions=" + supp + ":print_suppressions=0"};
}

TEST(CliRun, FramesAtTheRequestedSize) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  const Proc p =
      run({"run", kScenes + "/open_ground.json", "--out", out.string(), "--duration", "0.3",
           "--frames", "--width", "64", "--height", "48", "--fps", "10", "--quiet"},
          osmesa_leak_env(dir));
  ASSERT_EQ(p.code, 0) << describe(p);
  // Frames at t = 0, 0.1, 0.2, 0.3: four, numbered from 0 without holes.
  std::vector<std::string> frames;
  for (const auto& e : fs::directory_iterator(out / "frames"))
    frames.push_back(e.path().filename());
  std::sort(frames.begin(), frames.end());
  ASSERT_GE(frames.size(), 3u) << joined(frames);
  ASSERT_LE(frames.size(), 4u) << joined(frames);
  for (size_t k = 0; k < frames.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.png", k);
    ASSERT_EQ(frames[k], name);
    const PngInfo info = png_info((out / "frames" / name).string());
    ASSERT_TRUE(info.ok) << name << " is not a PNG";
    EXPECT_EQ(info.width, 64u) << name;
    EXPECT_EQ(info.height, 48u) << name;
    EXPECT_EQ(info.bit_depth, 8) << name;
    EXPECT_EQ(info.colour_type, 2) << name << ": expected RGB";
  }
  expect_no_temporaries(out);
}

bool ffmpeg_on_path() {
  const char* path = std::getenv("PATH");
  for (const std::string& d : split(path ? path : "", ':'))
    if (!d.empty() && ::access((fs::path(d) / "ffmpeg").c_str(), X_OK) == 0) return true;
  return false;
}

TEST(CliRun, VideoWhenFfmpegIsPresent) {
  if (!ffmpeg_on_path()) GTEST_SKIP() << "ffmpeg not on PATH";
  TempDir dir;
  const fs::path out = dir.path / "out";
  const Proc p =
      run({"run", kScenes + "/open_ground.json", "--out", out.string(), "--duration", "0.3",
           "--video", "--width", "64", "--height", "48", "--fps", "10", "--quiet"},
          osmesa_leak_env(dir));
  ASSERT_EQ(p.code, 0) << describe(p);
  const std::string mp4 = read_file((out / "video.mp4").string());
  ASSERT_GT(mp4.size(), 32u);
  EXPECT_EQ(mp4.compare(4, 4, "ftyp"), 0) << "video.mp4 should start with an ftyp box";
  // --video alone streams the frames into ffmpeg: no PNG files (those come with --frames).
  EXPECT_FALSE(fs::exists(out / "frames"));
  expect_no_temporaries(out);
  const Proc both =
      run({"run", kScenes + "/open_ground.json", "--out", out.string(), "--duration", "0.3",
           "--frames", "--video", "--width", "64", "--height", "48", "--fps", "10", "--quiet"},
          osmesa_leak_env(dir));
  ASSERT_EQ(both.code, 0) << describe(both);
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_00003.png"));
  EXPECT_EQ(read_file((out / "video.mp4").string()).compare(4, 4, "ftyp"), 0);
  expect_no_temporaries(out);
}

}  // namespace
