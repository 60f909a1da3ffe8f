// Signals through the command line: SIGTERM inside a long fallback stops at once; Ctrl-C
// while ffmpeg encodes keeps the frames and stops ffmpeg; figures handles SIGINT and SIGTERM
// like run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/reliability.hpp"

namespace {

using namespace snake::test::cli;
using Proc = BashProc;

TEST(CliReliability, SigtermInsideALongFallbackStopsAtOnce) {
  TempDir dir;
  // Every step runs Newton and then up to 1e5 Gauss-Seidel sweeps (the tolerance cannot be
  // met): seconds per step, and SIGTERM must still end the run within a fraction of one.
  const std::string scene = dir.write(
      "slow.json",
      R"({"ground": {}, "solver": {"max_fallback_iterations": 100000, "tolerance": 1e-300},
                       "simulation": {"duration": 600, "stop_unconverged_steps": 1000000}})");
  const fs::path out = dir.path / "out";
  const pid_t pid = spawn_bash(
      "exec " + sq(kExe) + " run " + sq(scene) + " --out " + sq(out.string()) + " --quiet",
      dir.file("o"), dir.file("e"));
  ASSERT_TRUE(wait_for_temporary(out, 30.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  double s = 0.0;
  EXPECT_EQ(wait_for(pid, 20.0, &s), 143) << read_file(dir.file("e"));
  EXPECT_LT(s, 1.0) << "seconds from SIGTERM to exit";
  expect_no_temporaries(out);
  const json j = read_json((out / "summary.json").string());
  EXPECT_EQ(j.value("stop_reason", ""), "interrupted") << j.dump(2);
}

// ---- 12. interrupted video encoding and figures ------------------------------------------------

// A stand-in ffmpeg on PATH: creates its output (the last argument), then takes 60 s unless a
// signal ends it (exit 255 on SIGINT, as ffmpeg does).
std::string fake_ffmpeg(const TempDir& dir) {
  const fs::path bin = dir.path / "bin";
  fs::create_directories(bin);
  const std::string path = (bin / "ffmpeg").string();
  std::ofstream(path) << "#!/bin/bash\ntrap 'exit 255' INT\ntrap 'exit 255' TERM\n"
                         "for a; do last=\"$a\"; done\n: > \"$last\"\nsleep 60 & wait\n";
  fs::permissions(path, fs::perms::owner_all);
  return bin.string();
}

void interrupt_video(bool whole_group) {
  TempDir dir;
  const std::string bin = fake_ffmpeg(dir);
  const fs::path out = dir.path / "out";
  const pid_t pid = spawn_bash("PATH=" + sq(bin) + ":\"$PATH\" exec " + sq(kExe) + " run " +
                                   sq(kScenes + "/open_ground.json") + " --out " +
                                   sq(out.string()) + " --frames --video --duration 0.2 --fps 10 " +
                                   "--width 64 --height 48 --quiet",
                               dir.file("o"), dir.file("e"));
  // Wait for the encoding (its temporary exists from the start: ffmpeg is fed while the run
  // goes on) and the last frame, so the signal comes while ffmpeg finishes the video.
  const auto t0 = Clock::now();
  bool encoding = false;
  while (!encoding && Clock::now() - t0 < std::chrono::seconds(60)) {
    for (const std::string& f : files_in(out))
      encoding = encoding || f.rfind("video.mp4.tmp", 0) == 0;
    encoding = encoding && fs::exists(out / "frames" / "frame_00002.png");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(encoding) << joined(files_in(out)) << read_file(dir.file("e"));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(::kill(whole_group ? -pid : pid, SIGINT), 0);
  double s = 0.0;
  EXPECT_EQ(wait_for(pid, 20.0, &s), 130) << read_file(dir.file("e"));
  EXPECT_LT(s, 2.0);
  EXPECT_NE(read_file(dir.file("e")).find("interrupted"), std::string::npos)
      << read_file(dir.file("e"));
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_00000.png")) << joined(files_in(out));
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_00002.png")) << joined(files_in(out));
  EXPECT_FALSE(fs::exists(out / "video.mp4"));
  expect_no_temporaries(out);
  ::kill(-pid, SIGKILL);  // the stand-in's sleep, if anything is left of the group
}

TEST(CliReliability, CtrlCWhileFfmpegEncodesExits130KeepingTheFrames) { interrupt_video(true); }

TEST(CliReliability, SigintToSnakesimAloneWhileEncodingStopsFfmpeg) { interrupt_video(false); }

TEST(CliReliability, FiguresHandlesSigintAndSigtermLikeRun) {
  for (int sig : {SIGINT, SIGTERM}) {
    TempDir dir;
    const fs::path out = dir.path / "figs";
    // 400 s of the paper scene take ~5 s (the default 20 s end within the 300 ms below on a
    // quiet machine, and the run then says "completed").
    const pid_t pid = spawn_bash("exec " + sq(kExe) + " figures --out " + sq(out.string()) +
                                     " --quiet --width 320 --height 96 --duration 400",
                                 dir.file("o"), dir.file("e"));
    ASSERT_TRUE(wait_for_temporary(out / "paper", 60.0)) << joined(files_in(out));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ASSERT_EQ(::kill(-pid, sig), 0);
    double s = 0.0;
    EXPECT_EQ(wait_for(pid, 20.0, &s), 128 + sig) << read_file(dir.file("e"));
    EXPECT_LT(s, 2.0);
    expect_no_temporaries(out);
    const json j = read_json((out / "paper" / "summary.json").string());
    EXPECT_EQ(j.value("stop_reason", ""), "interrupted") << j.dump(2);
    EXPECT_FALSE(fs::exists(out / "fig7.png"));
  }
}

}  // namespace
