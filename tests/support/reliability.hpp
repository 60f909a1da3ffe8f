// Helpers of the hostile-condition tests (tests/cli_reliability_*_test.cpp): snakesim started
// through bash (for closed descriptors, a file size limit or a mount) with a time limit, and
// the checks of what such a run leaves in its folder.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/process.hpp"

namespace snake::test::cli {

using Clock = std::chrono::steady_clock;

// Lines of a text; an unterminated last line is marked "<no newline>" (a half-written record).
inline std::vector<std::string> lines_marking_unterminated(const std::string& text) {
  std::vector<std::string> l;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      l.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) l.push_back(cur + "<no newline>");
  return l;
}

inline std::size_t fields(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

// 'single quoted' for bash.
inline std::string sq(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

struct BashProc {
  int code = -1;
  std::string out, err;
  double seconds = 0.0;
};

// Starts `bash -c script` in a process group of its own (kill(-pid, SIGINT) is then a
// terminal's Ctrl-C: it reaches children such as ffmpeg and gnuplot too).
inline pid_t spawn_bash(const std::string& script, const std::string& out_file,
                        const std::string& err_file) {
  SpawnOptions o;
  o.err_file = err_file;
  o.own_group = true;
  return spawn_process("/bin/bash", {"-c", script}, out_file, o);
}

// Runs a bash script (use "$EXE" for snakesim) to completion, at most `limit` seconds.
inline BashProc bash(const std::string& script, double limit = 120.0) {
  static TempDir io_dir;
  static int counter = 0;
  const std::string base = io_dir.file("p" + std::to_string(counter++));
  BashProc p;
  const pid_t pid = spawn_bash("EXE=" + sq(kExe) + "\n" + script, base + ".out", base + ".err");
  p.code = wait_for(pid, limit, &p.seconds);
  p.out = read_file(base + ".out");
  p.err = read_file(base + ".err");
  return p;
}

inline std::string describe(const BashProc& p) {
  return "exit " + std::to_string(p.code) + " after " + std::to_string(p.seconds) +
         " s\n--- stdout:\n" + p.out + "--- stderr:\n" + p.err;
}

inline bool has_temporary(const fs::path& dir) {
  for (const std::string& f : files_in(dir))
    if (f.find(".tmp") != std::string::npos) return true;
  return false;
}

// trajectory.csv: the header and only complete rows of 4 + 7 n numbers, t rising.
inline void expect_complete_trajectory(const std::string& path, int n, std::size_t min_rows) {
  const std::vector<std::string> l = lines_marking_unterminated(read_file(path));
  ASSERT_GE(l.size(), 1u + min_rows) << path;
  ASSERT_EQ(l[0].rfind("t,x_cg,y_cg,z_cg,x_1,", 0), 0u) << l[0];
  const std::size_t cols = 4 + 7 * static_cast<std::size_t>(n);
  double t_prev = -1.0;
  for (std::size_t r = 1; r < l.size(); ++r) {
    ASSERT_EQ(fields(l[r]), cols) << path << " row " << r << ": " << l[r].substr(0, 200);
    char* end = nullptr;
    const double t = std::strtod(l[r].c_str(), &end);
    ASSERT_EQ(*end, ',') << l[r].substr(0, 80);
    ASSERT_GT(t, t_prev);
    t_prev = t;
  }
}

// events.csv: the header and lines of 4 fields with a known kind.
inline void expect_clean_events(const std::string& path) {
  const std::vector<std::string> l = lines_marking_unterminated(read_file(path));
  ASSERT_FALSE(l.empty()) << path;
  EXPECT_EQ(l[0], "t,kind,link,target");
  for (std::size_t r = 1; r < l.size(); ++r) {
    ASSERT_EQ(fields(l[r]), 4u) << path << " row " << r << ": " << l[r];
    const bool known = l[r].find(",contact_close,") != std::string::npos ||
                       l[r].find(",contact_open,") != std::string::npos ||
                       l[r].find(",stick,") != std::string::npos ||
                       l[r].find(",slip,") != std::string::npos ||
                       l[r].find(",impact,") != std::string::npos;
    ASSERT_TRUE(known) << l[r];
  }
}

// Waits until some file in `dir` has ".tmp" in its name (the run loop has started).
inline bool wait_for_temporary(const fs::path& dir, double limit) {
  const auto t0 = Clock::now();
  while (!has_temporary(dir)) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > limit) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

inline const std::string kOpen = kScenes + "/open_ground.json";

// A sweep of `cases` (a JSON array of ground.friction values) over open_ground for `duration`.
inline std::string tiny_sweep(const TempDir& dir, const std::string& name,
                              const std::string& frictions, double duration = 0.05,
                              const std::string& scene = kOpen) {
  return dir.write(name, R"({"scene": ")" + scene + R"(", "set": {"simulation.duration": )" +
                             std::to_string(duration) + R"(}, "axes": {"ground.friction": )" +
                             frictions + "}}");
}

}  // namespace snake::test::cli
