// Issue 18, end to end: outputs that survive hostile conditions. Each test spawns the built
// snakesim (through bash where it needs closed descriptors, a file size limit or a mount) and
// checks the exit code, the files left in the output folder and the time to stop.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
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

#include "tests/support/files.hpp"
#include "tests/test_temp_dir.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::string kExe = SNAKESIM_EXE;
const std::string kScenes = std::string(SNAKESIM_ASSETS) + "/scenes";

using snake::test::TempDir;

using snake::test::read_file;

std::vector<std::string> lines_of(const std::string& text) {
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

std::size_t fields(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

// 'single quoted' for bash.
std::string sq(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

struct Proc {
  int code = -1;
  std::string out, err;
  double seconds = 0.0;
};

// Starts `bash -c script` with stdout/stderr to files; stdin /dev/null.
pid_t spawn_bash(const std::string& script, const std::string& out_file,
                 const std::string& err_file) {
  std::vector<std::string> argv_s{"/bin/bash", "-c", script};
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // A process group of its own: kill(-pid, SIGINT) is then a terminal's Ctrl-C (it reaches
  // children such as ffmpeg and gnuplot too).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/bin/bash", &fa, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    ADD_FAILURE() << "posix_spawn(bash): " << std::strerror(rc);
    return -1;
  }
  return pid;
}

int decode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// Waits up to `limit` seconds; kills and reports -1 beyond it.
int wait_for(pid_t pid, double limit, double* seconds = nullptr) {
  const auto t0 = Clock::now();
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (r == pid) {
      if (seconds) *seconds = s;
      return decode(status);
    }
    if (r < 0) return -1;
    if (s > limit) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      if (seconds) *seconds = s;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// Runs a bash script (use "$EXE" for snakesim) to completion, at most `limit` seconds.
Proc bash(const std::string& script, double limit = 120.0) {
  static TempDir io_dir;
  static int counter = 0;
  const std::string base = io_dir.file("p" + std::to_string(counter++));
  Proc p;
  const pid_t pid = spawn_bash("EXE=" + sq(kExe) + "\n" + script, base + ".out", base + ".err");
  p.code = wait_for(pid, limit, &p.seconds);
  p.out = read_file(base + ".out");
  p.err = read_file(base + ".err");
  return p;
}

std::string describe(const Proc& p) {
  return "exit " + std::to_string(p.code) + " after " + std::to_string(p.seconds) +
         " s\n--- stdout:\n" + p.out + "--- stderr:\n" + p.err;
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += "  " + x + "\n";
  return s;
}

void expect_no_temporaries(const fs::path& dir) {
  for (const std::string& f : files_in(dir)) {
    EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
    EXPECT_EQ(f.find(".part-"), std::string::npos) << f;
  }
}

bool has_temporary(const fs::path& dir) {
  for (const std::string& f : files_in(dir))
    if (f.find(".tmp") != std::string::npos) return true;
  return false;
}

json read_json(const std::string& path) {
  return json::parse(read_file(path), nullptr, /*allow_exceptions=*/false);
}

// trajectory.csv: the header and only complete rows of 4 + 7 n numbers, t rising.
void expect_complete_trajectory(const std::string& path, int n, std::size_t min_rows) {
  const std::vector<std::string> l = lines_of(read_file(path));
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
void expect_clean_events(const std::string& path) {
  const std::vector<std::string> l = lines_of(read_file(path));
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
bool wait_for_temporary(const fs::path& dir, double limit) {
  const auto t0 = Clock::now();
  while (!has_temporary(dir)) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > limit) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// ---- 1. closed standard descriptors ----------------------------------------------------------

TEST(CliReliability, ClosedStderrDoesNotLeakIntoOutputs) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  // Not --quiet: progress lines go to stderr, which is closed.
  const Proc p = bash("exec \"$EXE\" run " + sq(kScenes + "/paper.json") + " --out " +
                      sq(out.string()) + " --duration 1 2>&-");
  ASSERT_EQ(p.code, 0) << describe(p);
  expect_complete_trajectory((out / "trajectory.csv").string(), 11, 101);
  expect_clean_events((out / "events.csv").string());
  EXPECT_FALSE(read_json((out / "summary.json").string()).is_discarded());
}

TEST(CliReliability, ClosedStdoutAndStderrDoNotLeakIntoOutputs) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  const Proc p = bash("exec \"$EXE\" run " + sq(kScenes + "/paper.json") + " --out " +
                      sq(out.string()) + " --duration 1 >&- 2>&- <&-");
  ASSERT_EQ(p.code, 0) << describe(p);
  expect_complete_trajectory((out / "trajectory.csv").string(), 11, 101);
  expect_clean_events((out / "events.csv").string());
  const json s = read_json((out / "summary.json").string());
  ASSERT_FALSE(s.is_discarded());
  EXPECT_EQ(s.value("stop_reason", ""), "completed");
}

// ---- 2. two runs into one folder ---------------------------------------------------------------

TEST(CliReliability, SecondRunIntoALockedFolderFailsAtOnce) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  const pid_t first = spawn_bash("exec " + sq(kExe) + " run " + sq(kScenes + "/open_ground.json") +
                                     " --out " + sq(out.string()) + " --duration 600 --quiet",
                                 dir.file("1.out"), dir.file("1.err"));
  ASSERT_GT(first, 0);
  ASSERT_TRUE(wait_for_temporary(out, 30.0)) << joined(files_in(out));
  // The first run's temporaries carry its pid: no other run can open them.
  bool pid_named = false;
  for (const std::string& f : files_in(out))
    pid_named = pid_named || f.find(".tmp-" + std::to_string(first) + "-") != std::string::npos;
  EXPECT_TRUE(pid_named) << joined(files_in(out));

  const Proc second = bash("exec \"$EXE\" run " + sq(kScenes + "/open_ground.json") + " --out " +
                               sq(out.string()) + " --duration 0.1 --quiet",
                           30.0);
  EXPECT_EQ(second.code, 2) << describe(second);
  EXPECT_NE(second.err.find("another snakesim is writing into this output folder"),
            std::string::npos)
      << describe(second);
  EXPECT_NE(second.err.find(out.string()), std::string::npos) << describe(second);
  EXPECT_LT(second.seconds, 5.0);

  ASSERT_EQ(::kill(first, SIGTERM), 0);
  double stop_s = 0.0;
  EXPECT_EQ(wait_for(first, 10.0, &stop_s), 143) << read_file(dir.file("1.err"));
  EXPECT_LT(stop_s, 2.0);
  expect_no_temporaries(out);
  expect_complete_trajectory((out / "trajectory.csv").string(), 11, 1);
  // The folder is free again once the first run has ended.
  const Proc third = bash("exec \"$EXE\" run " + sq(kScenes + "/open_ground.json") + " --out " +
                          sq(out.string()) + " --duration 0.1 --quiet");
  EXPECT_EQ(third.code, 0) << describe(third);
  expect_complete_trajectory((out / "trajectory.csv").string(), 11, 11);
}

// ---- 3. write errors ------------------------------------------------------------------------

// A failed write stops the run: exit 3, write_failed with file and errno in summary.json, the
// complete rows kept under the final name, no temporary left.
// `written_dir` is the folder the run wrote into (out may be a copy of it). On a full disk the
// other files' buffered rows may not fit either: `events_may_be_empty`.
void expect_write_failed(const Proc& p, const fs::path& out, int expected_errno, double duration,
                         const fs::path& written_dir, bool events_may_be_empty) {
  EXPECT_EQ(p.code, 3) << describe(p);
  EXPECT_NE(p.err.find("write_failed"), std::string::npos) << describe(p);
  EXPECT_NE(p.err.find("trajectory.csv"), std::string::npos) << describe(p);
  expect_no_temporaries(out);
  const json s = read_json((out / "summary.json").string());
  ASSERT_FALSE(s.is_discarded()) << read_file((out / "summary.json").string());
  EXPECT_EQ(s.value("status", ""), "stopped") << s.dump(2);
  EXPECT_EQ(s.value("stop_reason", ""), "write_failed") << s.dump(2);
  ASSERT_TRUE(s.contains("write_error")) << s.dump(2);
  EXPECT_EQ(s["write_error"].value("file", ""), (written_dir / "trajectory.csv").string());
  EXPECT_EQ(s["write_error"].value("errno", 0), expected_errno) << s.dump(2);
  EXPECT_NE(s["write_error"].value("message", "").find(std::strerror(expected_errno)),
            std::string::npos)
      << s.dump(2);
  // Stopped at once: far before the end of the scene.
  EXPECT_LT(s.value("t_end", 1e9), 0.5 * duration) << s.dump(2);
  expect_complete_trajectory((out / "trajectory.csv").string(), 11, 10);
  if (events_may_be_empty && read_file((out / "events.csv").string()).empty()) return;
  expect_clean_events((out / "events.csv").string());
}

TEST(CliReliability, FileSizeLimitStopsTheRunWithWriteFailed) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  // 300 KiB per file: trajectory.csv (about 1.7 kB a row at 100 Hz) hits it after ~1.8 s of
  // a 60 s run; writes beyond it fail with EFBIG (SIGXFSZ ignored).
  const Proc p =
      bash("trap '' XFSZ; ulimit -f 300; exec \"$EXE\" run " + sq(kScenes + "/paper.json") +
           " --out " + sq(out.string()) + " --duration 60 --quiet");
  expect_write_failed(p, out, EFBIG, 60.0, out, false);
}

TEST(CliReliability, FullTmpfsStopsTheRunWithWriteFailed) {
  TempDir dir;
  const fs::path mnt = dir.path / "mnt";
  fs::create_directories(mnt);
  // A private mount namespace (as root, or as an unprivileged user namespace when allowed).
  const std::string probe = "unshare -rm true 2>/dev/null || unshare -m true 2>/dev/null";
  if (bash(probe).code != 0) GTEST_SKIP() << "mount namespaces are not allowed here: no tmpfs test";
  const std::string script =
      "u='unshare -m'; unshare -rm true 2>/dev/null && u='unshare -rm'\n"
      "exec $u bash -c " +
      sq("mount -t tmpfs -o size=256k snakesim_test " + sq(mnt.string()) +
         " || exit 77\n\"$0\" run " + sq(kScenes + "/paper.json") + " --out " +
         sq((mnt / "out").string()) + " --duration 60 --quiet\nrc=$?\ncp -r " +
         sq((mnt / "out").string()) + " " + sq(dir.file("copy")) + "\nexit $rc") +
      " \"$EXE\"";
  const Proc p = bash(script);
  if (p.code == 77) GTEST_SKIP() << "mounting a tmpfs is not allowed here: " << p.err;
  expect_write_failed(p, dir.path / "copy", ENOSPC, 60.0, mnt / "out", true);
}

// ---- 4. symlinks ----------------------------------------------------------------------------

TEST(CliReliability, PlantedSymlinksAreNeverFollowed) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  fs::create_directories(out);
  const std::string precious = dir.write("precious", "precious data\n");
  for (const char* name : {"trajectory.csv.tmp", "events.csv.tmp", "summary.json.tmp",
                           "trajectory.csv", "summary.json"})
    fs::create_symlink(precious, out / name);
  const Proc p = bash("exec \"$EXE\" run " + sq(kScenes + "/open_ground.json") + " --out " +
                      sq(out.string()) + " --duration 0.1 --quiet");
  EXPECT_EQ(p.code, 0) << describe(p);
  EXPECT_EQ(read_file(precious), "precious data\n");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out / "trajectory.csv")));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out / "summary.json")));
  expect_complete_trajectory((out / "trajectory.csv").string(), 11, 11);
}

// ---- 5. unusable --out, found before the first step --------------------------------------

TEST(CliReliability, UnusableOutFolderIsFoundBeforeTheFirstStep) {
  TempDir dir;
  const std::string a_file = dir.write("a_file", "x");
  const std::string scene = kScenes + "/paper.json";
  struct Case {
    std::string out, why;
  };
  const std::vector<Case> cases = {{a_file, "a regular file"},
                                   {a_file + "/out", "below a regular file"},
                                   {"/proc/self/snakesim_out", "a folder that cannot be made"},
                                   {"/proc/self", "a folder that takes no files"}};
  for (const Case& c : cases) {
    // 600 s of simulated time would take minutes: the failure must come first.
    const Proc p = bash(
        "exec \"$EXE\" run " + sq(scene) + " --out " + sq(c.out) + " --duration 600 --quiet", 60.0);
    EXPECT_EQ(p.code, 2) << c.why << "\n" << describe(p);
    EXPECT_NE(p.err.find(c.out), std::string::npos) << c.why << "\n" << describe(p);
    EXPECT_LT(p.seconds, 5.0) << c.why;
  }
  EXPECT_EQ(read_file(a_file), "x");
}

// ---- 6-10 through the command line: bad scenes and options are exit 2, at once -------------

TEST(CliReliability, ValidatorLimitsExit2NamingTheField) {
  TempDir dir;
  struct Case {
    std::string scene, expected;
  };
  const std::vector<Case> cases = {
      {R"({"obstacles": [{"center": [1e160, 0], "radius": 0.2}, {"center": [1e161, 1], "radius": 0.2}]})",
       "obstacles[0].center: must be within +-1e+06 m"},
      {R"({"simulation": {"sample_rate": 1e300}})",
       "simulation.sample_rate: must be <= 1 / simulation.dt"},
      {R"({"solver": {"max_fallback_iterations": 2147483647, "tolerance": 1e-300}})",
       "solver.max_fallback_iterations: must be <= 100000"},
  };
  for (const Case& c : cases) {
    const std::string scene = dir.write("s.json", c.scene);
    for (const char* cmd : {"validate", "run"}) {
      const fs::path out = dir.path / "out";
      const std::string args =
          std::string(cmd) == "run" ? " --out " + sq(out.string()) + " --quiet" : "";
      const Proc p = bash("exec \"$EXE\" " + std::string(cmd) + " " + sq(scene) + args, 30.0);
      EXPECT_EQ(p.code, 2) << cmd << " " << c.scene << "\n" << describe(p);
      EXPECT_NE(p.err.find(scene + ": " + c.expected), std::string::npos) << describe(p);
      EXPECT_LT(p.seconds, 5.0);
      EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
    }
  }
  // The command line's overrides are held to the same limits.
  const Proc p = bash("exec \"$EXE\" run " + sq(kScenes + "/paper.json") + " --out " +
                          sq(dir.file("o2")) + " --sample-rate 1e300 --quiet",
                      30.0);
  EXPECT_EQ(p.code, 2) << describe(p);
  EXPECT_NE(p.err.find("simulation.sample_rate: must be <= 1 / simulation.dt = 1000 Hz"),
            std::string::npos)
      << describe(p);
  // --dt 0.02 makes the paper's 100 Hz more than one row per step.
  const Proc q = bash("exec \"$EXE\" run " + sq(kScenes + "/paper.json") + " --out " +
                          sq(dir.file("o3")) + " --dt 0.02 --quiet --duration 0.1",
                      30.0);
  EXPECT_EQ(q.code, 2) << describe(q);
  EXPECT_NE(q.err.find("must be <= 1 / simulation.dt = 50 Hz"), std::string::npos) << describe(q);
}

TEST(CliReliability, ValidateDevZeroStopsAtTheSizeLimit) {
  const Proc p = bash("exec \"$EXE\" validate /dev/zero", 60.0);
  EXPECT_EQ(p.code, 2) << describe(p);
  // Refused before it is opened since issue 26 (not a regular file), before by its size.
  EXPECT_NE(p.err.find("/dev/zero: not a regular file (a character device)"), std::string::npos)
      << describe(p);
  EXPECT_LT(p.seconds, 20.0);
}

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

// ---- 11. frame sizes -------------------------------------------------------------------------

TEST(CliReliability, FrameSizesBeyondTheRenderersLimitsExit2BeforeRunning) {
  TempDir dir;
  struct Case {
    std::string size, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"--width 20000 --height 20000", "is beyond OSMesa's maximum of"},
           {"--width 100000 --height 10", "--width 100000 is beyond OSMesa's maximum of"},
           {"--width 10 --height 100000", "--height 100000 is beyond OSMesa's maximum of"},
           {"--width 12000 --height 12000", "more than the budget of 2048 MB"}}) {
    const fs::path out = dir.path / "out";
    const Proc p = bash("exec \"$EXE\" run " + sq(kScenes + "/paper.json") + " --out " +
                            sq(out.string()) + " --frames --duration 600 --quiet " + c.size,
                        60.0);
    EXPECT_EQ(p.code, 2) << c.size << "\n" << describe(p);
    EXPECT_NE(p.err.find(c.expected), std::string::npos) << c.size << "\n" << describe(p);
    EXPECT_LT(p.seconds, 10.0) << c.size;
    EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  }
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

// ---- issue 26 (second round) and the sweep items of issue 25 ------------------------------

const std::string kOpen = kScenes + "/open_ground.json";

// A sweep of `cases` (a JSON array of ground.friction values) over open_ground for `duration`.
std::string tiny_sweep(const TempDir& dir, const std::string& name, const std::string& frictions,
                       double duration = 0.05, const std::string& scene = kOpen) {
  return dir.write(name, R"({"scene": ")" + scene + R"(", "set": {"simulation.duration": )" +
                             std::to_string(duration) + R"(}, "axes": {"ground.friction": )" +
                             frictions + "}}");
}

// Item 11: a rewrite that fails on a full disk (here a file size limit of 0) keeps the old
// file: sweep.json at 0 bytes made the folder unresumable, results.csv lost its header.
TEST(CliReliability, FailedRewritesOnAFullDiskKeepTheOldFiles) {
  TempDir dir;
  const std::string sw = tiny_sweep(dir, "s.json", "[0.05, 0.1]");
  const fs::path out = dir.path / "out";
  const Proc first = bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string()) +
                          " --quiet --keep-runs -j 1");
  ASSERT_EQ(first.code, 0) << describe(first);
  const std::string plan = read_file(out / "sweep.json"), rows = read_file(out / "results.csv");
  ASSERT_FALSE(plan.empty());
  ASSERT_NE(rows.find("\n1,0,"), std::string::npos) << rows;
  for (const char* extra : {"", " --keep-runs"}) {
    const Proc again = bash("trap '' XFSZ; ulimit -f 0; exec \"$EXE\" sweep " + sq(sw) + " --out " +
                            sq(out.string()) + " --quiet -j 1" + extra);
    EXPECT_NE(again.code, 0) << describe(again);
    EXPECT_EQ(read_file(out / "sweep.json"), plan) << extra;
    EXPECT_EQ(read_file(out / "results.csv"), rows) << extra;
    expect_no_temporaries(out);
  }
  // A run that cannot write leaves no empty summary.json, scene.json or columns.json.
  const fs::path run_out = dir.path / "run";
  const Proc r = bash("trap '' XFSZ; ulimit -f 0; exec \"$EXE\" run " + sq(kOpen) + " --out " +
                      sq(run_out.string()) + " --duration 0.05 --quiet");
  EXPECT_EQ(r.code, 3) << describe(r);
  for (const char* f : {"summary.json", "scene.json", "columns.json"}) {
    std::error_code ec;
    if (fs::exists(run_out / f, ec)) {
      EXPECT_GT(fs::file_size(run_out / f, ec), 0u) << f << " is empty under its final name";
    }
  }
  expect_no_temporaries(run_out);
}

// Item 12: a sweep locks its folder as run does.
TEST(CliReliability, SecondSweepIntoALockedFolderIsRefused) {
  TempDir dir;
  const std::string sw = tiny_sweep(dir, "s.json", "[0.05]", 600.0);
  const fs::path out = dir.path / "out";
  const pid_t first = spawn_bash(
      "exec " + sq(kExe) + " sweep " + sq(sw) + " --out " + sq(out.string()) + " --quiet -j 1",
      dir.file("1.out"), dir.file("1.err"));
  ASSERT_GT(first, 0);
  const auto t0 = Clock::now();
  while (!fs::exists(out / "sweep.json") &&
         std::chrono::duration<double>(Clock::now() - t0).count() < 30.0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const Proc second =
      bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string()) + " --quiet", 30.0);
  EXPECT_EQ(second.code, 2) << describe(second);
  EXPECT_NE(second.err.find("another snakesim is writing into this output folder"),
            std::string::npos)
      << describe(second);
  const Proc run = bash("exec \"$EXE\" run " + sq(kOpen) + " --out " + sq(out.string()) +
                        " --duration 0.01 --quiet");
  EXPECT_EQ(run.code, 2) << describe(run);
  ASSERT_EQ(::kill(first, SIGTERM), 0);
  EXPECT_EQ(wait_for(first, 20.0), 143) << read_file(dir.file("1.err"));
}

// Item 14: --keep-runs never writes through a symlink planted at a case's folder.
TEST(CliReliability, KeepRunsReplacesAPlantedSymlinkInsteadOfFollowingIt) {
  TempDir dir;
  const std::string sw = tiny_sweep(dir, "s.json", "[0.05]");
  const fs::path out = dir.path / "out", victim = dir.path / "victim";
  fs::create_directories(out / "runs");
  fs::create_directories(victim);
  dir.write("victim/precious", "precious\n");
  fs::create_symlink(victim, out / "runs" / "case_000000_r0");
  const Proc p = bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string()) +
                      " --quiet --keep-runs -j 1");
  EXPECT_EQ(p.code, 0) << describe(p);
  EXPECT_EQ(files_in(victim), std::vector<std::string>{"precious"});
  EXPECT_EQ(read_file(victim / "precious"), "precious\n");
  const fs::path run = out / "runs" / "case_000000_r0";
  EXPECT_TRUE(fs::is_directory(fs::symlink_status(run)));
  EXPECT_EQ(read_json((run / "summary.json").string()).value("stop_reason", ""), "completed");
}

// Item 2: a byte that is not UTF-8 in --out, the scene path or a --set string.
TEST(CliReliability, NonUtf8PathsAndStringsAreAcceptedAndTheJsonStaysValid) {
  TempDir dir;
  const std::string bad = "caf\xe9";
  const fs::path scene_dir = dir.path / bad;
  fs::create_directories(scene_dir);
  fs::copy_file(kOpen, scene_dir / "scene.json");
  const fs::path out = dir.path / ("out" + bad);
  const Proc p = bash("exec \"$EXE\" run " + sq((scene_dir / "scene.json").string()) + " --out " +
                      sq(out.string()) + " --duration 0.05 --quiet --set " +
                      sq("description=" + bad + " \xff"));
  ASSERT_EQ(p.code, 0) << describe(p);
  for (const char* f : {"summary.json", "scene.json", "columns.json"}) {
    const std::string text = read_file(out / f);
    EXPECT_FALSE(json::parse(text, nullptr, false).is_discarded()) << f << ":\n" << text;
  }
  // The command line in summary.json holds the path and the string, each bad byte U+FFFD.
  const std::string cmd = read_json((out / "summary.json").string()).value("command_line", "");
  EXPECT_NE(cmd.find("outcaf\xef\xbf\xbd"), std::string::npos) << cmd;
  EXPECT_NE(cmd.find("description=caf\xef\xbf\xbd \xef\xbf\xbd"), std::string::npos) << cmd;
  expect_no_temporaries(out);
  const std::string sw = tiny_sweep(dir, "s.json", "[0.05]");
  const Proc s = bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string() + "_sweep") +
                      " --quiet --set " + sq("description=" + bad));
  ASSERT_EQ(s.code, 0) << describe(s);
  EXPECT_FALSE(
      json::parse(read_file(out.string() + "_sweep/sweep.json"), nullptr, false).is_discarded());
}

// Items 4 and 8: a FIFO (open() blocked forever, deaf to SIGINT and SIGTERM), /dev/zero or a
// symlink where a scene or a sweep folder's own file should be: exit 2 at once.
TEST(CliReliability, FifosDevicesAndSymlinksAsInputsExit2AtOnce) {
  TempDir dir;
  const std::string fifo = dir.file("scene.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Proc v = bash("exec \"$EXE\" validate " + sq(fifo), 10.0);
  EXPECT_EQ(v.code, 2) << describe(v);
  EXPECT_NE(v.err.find("not a regular file (a FIFO)"), std::string::npos) << describe(v);
  v = bash("exec \"$EXE\" run " + sq(fifo) + " --out " + sq(dir.file("r")), 10.0);
  EXPECT_EQ(v.code, 2) << describe(v);
  const std::string sw = tiny_sweep(dir, "s.json", "[0.05]");
  for (const char* name : {"sweep.json", "results.csv", "timing.csv"}) {
    for (int kind = 0; kind < 2; ++kind) {
      const fs::path out = dir.path / (std::string("o_") + name + std::to_string(kind));
      fs::create_directories(out);
      if (kind == 0)
        ASSERT_EQ(::mkfifo((out / name).c_str(), 0600), 0);
      else
        fs::create_symlink("/dev/zero", out / name);
      const Proc s =
          bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string()) + " --quiet", 10.0);
      EXPECT_EQ(s.code, 2) << name << " " << kind << ": " << describe(s);
      EXPECT_NE(s.err.find(name + std::string(": not a regular file")), std::string::npos)
          << describe(s);
    }
  }
  // A directory as DIR/sweep.json is no "different sweep".
  const fs::path out = dir.path / "o_dir";
  fs::create_directories(out / "sweep.json");
  const Proc s = bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string()) + " --quiet");
  EXPECT_EQ(s.code, 2) << describe(s);
  EXPECT_NE(s.err.find("sweep.json: not a regular file (a directory)"), std::string::npos)
      << describe(s);
}

// Issue 25 item 6: invalid or failed cases give exit 3 with every row written; summary.csv
// and plot-sweep count the missing runs; nothing to plot is exit 2, gnuplot missing exit 3.
TEST(CliReliability, SweepsWithInvalidCasesExit3AndCountWhatIsMissing) {
  TempDir dir;
  const std::string sw = tiny_sweep(dir, "s.json", "[0.05, -1]");
  const fs::path out = dir.path / "out";
  const Proc p = bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string()) + " -j 1");
  EXPECT_EQ(p.code, 3) << describe(p);
  EXPECT_NE(p.err.find("1 of 2 runs failed or were invalid"), std::string::npos) << describe(p);
  const std::string rows = read_file(out / "results.csv");
  EXPECT_NE(rows.find("\n0,0,0.05,ok,"), std::string::npos) << rows;
  EXPECT_NE(rows.find("\n1,0,-1,invalid,"), std::string::npos) << rows;
  const std::string summary = read_file(out / "summary.csv");
  EXPECT_EQ(summary.substr(0, summary.find('\n')),
            "ground.friction,repeats,distance_mean,distance_std,distance_min,distance_max,"
            "x_cg_end_mean,x_cg_end_std,x_cg_end_min,x_cg_end_max,missing")
      << summary;
  EXPECT_NE(summary.find("\n0.05,1,"), std::string::npos) << summary;
  EXPECT_NE(summary.find(",0\n-1,0,nan,nan,nan,nan,nan,nan,nan,nan,1\n"), std::string::npos)
      << summary;
  // The rerun finds every row done and still says the sweep is not whole.
  const Proc again =
      bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string()) + " --quiet -j 1");
  EXPECT_EQ(again.code, 3) << describe(again);
  const Proc plot = bash("exec \"$EXE\" plot-sweep " + sq(out.string()));
  if (plot.code == 0) {
    EXPECT_NE(plot.err.find("1 runs missing"), std::string::npos) << describe(plot);
  }
  const Proc no_gnuplot =
      bash("PATH=/nonexistent exec \"$EXE\" plot-sweep " + sq(out.string()) + " --name x");
  EXPECT_EQ(no_gnuplot.code, 3) << describe(no_gnuplot);

  const std::string all_bad = tiny_sweep(dir, "bad.json", "[-1, -2]");
  const fs::path out2 = dir.path / "out2";
  const Proc b =
      bash("exec \"$EXE\" sweep " + sq(all_bad) + " --out " + sq(out2.string()) + " --quiet -j 1");
  EXPECT_EQ(b.code, 3) << describe(b);
  const Proc nothing = bash("exec \"$EXE\" plot-sweep " + sq(out2.string()));
  EXPECT_EQ(nothing.code, 2) << describe(nothing);
  EXPECT_NE(nothing.err.find("nothing to plot: none of the 2 cases has a completed run (2 runs "
                             "missing"),
            std::string::npos)
      << describe(nothing);
}

// Issue 25 item 6: the resume keys on the scene's content; a changed scene is refused with
// exit 2 saying so (README, "Sweeps").
TEST(CliReliability, ResumeAfterTheSceneFileChangedIsRefusedSayingWhy) {
  TempDir dir;
  const std::string scene = dir.write("scene.json", read_file(kOpen));
  const std::string sw = tiny_sweep(dir, "s.json", "[0.05]", 0.05, scene);
  const fs::path out = dir.path / "out";
  ASSERT_EQ(bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string()) + " --quiet").code,
            0);
  std::string text = read_file(scene);
  text.replace(text.find("\"mass\": 7.0"), 11, "\"mass\": 8.0");
  dir.write("scene.json", text);
  const Proc p = bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(out.string()) + " --quiet");
  EXPECT_EQ(p.code, 2) << describe(p);
  EXPECT_NE(p.err.find("the scene file's content changed since"), std::string::npos) << describe(p);
}

// Item 17: an unknown nested key names the axis or the --set, not the scene file.
TEST(CliReliability, UnknownNestedKeysNameTheAxisOrTheSet) {
  TempDir dir;
  const std::string sw =
      dir.write("s.json", R"({"scene": ")" + kOpen + R"(", "axes": {"snake.foo.bar": [1, 2]}})");
  const Proc p =
      bash("exec \"$EXE\" sweep " + sq(sw) + " --out " + sq(dir.file("out")) + " --quiet");
  EXPECT_EQ(p.code, 2) << describe(p);
  EXPECT_NE(p.err.find("s.json: axes.snake.foo.bar: not a field of the scene"), std::string::npos)
      << describe(p);
  const Proc v = bash("exec \"$EXE\" validate " + sq(kOpen) + " --set foo.bar=1");
  EXPECT_EQ(v.code, 2) << describe(v);
  EXPECT_NE((v.out + v.err).find("--set foo.bar: unknown field"), std::string::npos) << describe(v);
}

// Item 16 (and 4): plot of a bad trajectory.csv is bad input, exit 2, not 3; an 8 GB one is
// refused by its size.
TEST(CliReliability, PlotOfBadCsvsExits2) {
  TempDir dir;
  const std::string good = "t,x_cg,y_cg,z_cg\n0,0,0,0\n0.1,0.1,0,0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"missing column", "t,x_cg,z_cg\n0,0,0\n"},
      {"text in a number", "t,x_cg,y_cg,z_cg\n0,zero,0,0\n"},
      {"ragged row", "t,x_cg,y_cg,z_cg\n0,0,0\n"},
      {"no rows", "t,x_cg,y_cg,z_cg\n"},
      {"nan", "t,x_cg,y_cg,z_cg\n0,nan,0,0\n0.1,NaN,0,0\n"},
      {"sparse 8 GB", ""}};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto& [why, text] = cases[k];
    const fs::path run = dir.path / ("run_" + std::to_string(k));
    fs::create_directories(run);
    std::ofstream(run / "events.csv") << "t,kind,link,target\n";
    std::ofstream(run / "trajectory.csv") << (text.empty() ? good : text);
    if (text.empty()) fs::resize_file(run / "trajectory.csv", std::uintmax_t{8} << 30);
    const Proc p = bash("exec \"$EXE\" plot " + sq(run.string()), 30.0);
    EXPECT_EQ(p.code, 2) << why << ": " << describe(p);
    EXPECT_NE(p.err.find("trajectory.csv"), std::string::npos) << why << ": " << describe(p);
    EXPECT_LT(p.seconds, 10.0) << why;
  }
}

// Item 6: -j 2000 under an address-space limit runs on the threads the system gives (it
// aborted on thread creation).
TEST(CliReliability, MoreThreadsThanTheSystemGivesRunOnFewer) {
  TempDir dir;
  const std::string sw = tiny_sweep(dir, "s.json", "[0.05, 0.06, 0.07]", 0.02);
  const Proc p = bash("ulimit -v 2000000; exec \"$EXE\" sweep " + sq(sw) + " --out " +
                      sq(dir.file("out")) + " --quiet -j 2000");
  EXPECT_EQ(p.code, 0) << describe(p);
  EXPECT_NE(p.err.find("-j 2000: the system started only"), std::string::npos) << describe(p);
  EXPECT_NE(read_file(dir.file("out/results.csv")).find("\n2,0,0.07,ok,"), std::string::npos);
}

}  // namespace
