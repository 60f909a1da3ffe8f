// Issue 18, end to end: outputs that survive hostile conditions: closed standard descriptors,
// two runs into one folder, write errors, planted symlinks, an unusable --out. Each test spawns
// the built snakesim (through bash where it needs closed descriptors, a file size limit or a
// mount) and checks the exit code, the files left in the output folder and the time to stop.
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

}  // namespace
