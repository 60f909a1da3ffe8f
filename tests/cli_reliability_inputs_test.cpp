// Hostile inputs through the command line: bad scenes and options are exit 2 at once, and so
// are frame sizes beyond the renderer's limits, FIFOs, devices and symlinks as inputs; paths and
// strings that are not UTF-8 are accepted and the JSON stays valid.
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

}  // namespace
