// Issue 19, end to end (spawns SNAKESIM_EXE): command-line errors exit 2 with a short message;
// --video without ffmpeg exits 2 before simulating; --camera is checked without --frames;
// figures --duration must be a finite number > 0; a scene without `ground` runs on the paper's
// ground; tools/test.sh sets the options it relies on and checks every ctest run's count.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/files.hpp"
#include "tests/support/process.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kExe = SNAKESIM_EXE;
const fs::path kSource = fs::path(SNAKESIM_ASSETS).parent_path();
const std::string kOpen = (kSource / "assets/scenes/open_ground.json").string();

using snake::test::read_file;
using snake::test::TempDir;

struct Proc {
  int code = -1;
  std::string out, err;
};

std::string describe(const Proc& p) {
  return "exit " + std::to_string(p.code) + "\n--- stdout:\n" + p.out + "--- stderr:\n" + p.err;
}

// Runs `program args` with stdin from /dev/null; `path_env` replaces PATH when not empty.
Proc spawn_wait(const std::string& program, const std::vector<std::string>& args,
                const std::string& path_env = "") {
  static TempDir io("snakesim_exit_");
  static int counter = 0;
  const std::string base = io.file("p" + std::to_string(counter++));
  snake::test::SpawnOptions o;
  if (!path_env.empty()) o.env = snake::test::environment({"PATH:=" + path_env});
  o.err_file = base + ".err";
  Proc p;
  p.code = snake::test::wait_code(snake::test::spawn_process(program, args, base + ".out", o));
  p.out = read_file(base + ".out");
  p.err = read_file(base + ".err");
  return p;
}

Proc snakesim(const std::vector<std::string>& args, const std::string& path_env = "") {
  return spawn_wait(kExe, args, path_env);
}

// ---- 2: exit codes of the command line ------------------------------------------------------

TEST(CliExitCodes, CommandLineErrorsExit2WithAShortMessage) {
  TempDir t("snakesim_exit_");
  const std::string out = (t.path / "out").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"run", kOpen, "--out", out, "--width", "0"}, "--width"},        // was 105
      {{"run", kOpen, "--out", out, "--fps", "2.5"}, "--fps"},          // was 105
      {{"run", kOpen}, "--out"},                                        // was 106
      {{"run", kOpen, "--out", out, "surplus"}, "surplus"},             // was 109
      {{"run", kOpen, "--out", out, "--camera", "bogus"}, "--camera"},  // was accepted
      {{"run", kOpen, "--out", out, "--dt", "nan"}, "--dt"},
      {{"figures", "--out", out, "--duration", "-1"}, "--duration"},   // was a 20 s run
      {{"figures", "--out", out, "--duration", "nan"}, "--duration"},  // was a 20 s run
      {{"figures", "--out", out, "--width", "0"}, "--width"},
      {{"run", kOpen, "--out", out, "--camera-position", "1,2,3"}, "--camera fixed"},
      {{"run", kOpen, "--out", out, "--camera", "fixed"}, "--camera-position"},
      {{"run", kOpen, "--out", out, "--camera", "fixed", "--camera-position", "1,2"},
       "--camera-position"},
      {{"run", kOpen, "--out", out, "--follow-elevation", "95"}, "--follow-elevation"},
      {{"validate"}, "scene"},
      {{"plot", (t.path / "no_such_run").string()}, "no_such_run"},
  };
  for (const auto& [args, name] : cases) {
    SCOPED_TRACE(args[0] + " ... " + args.back());
    const Proc p = snakesim(args);
    EXPECT_EQ(p.code, 2) << describe(p);
    EXPECT_NE(p.err.find(name), std::string::npos) << describe(p);
    EXPECT_LT(p.err.size(), 400u) << "a short message, not a 300-digit range\n" << describe(p);
    EXPECT_FALSE(fs::exists(out)) << "nothing may be written";
  }
}

TEST(CliExitCodes, VideoWithoutFfmpegExits2BeforeSimulating) {
  TempDir t("snakesim_exit_");
  const fs::path out = t.path / "out";
  // A PATH with no ffmpeg; a long run (20 s of simulated time), so a run that simulated first
  // would leave a trajectory behind.
  const Proc p = snakesim({"run", kOpen, "--out", out.string(), "--video", "--quiet"},
                          (t.path / "empty_bin").string());
  EXPECT_EQ(p.code, 2) << describe(p);
  EXPECT_NE(p.err.find("ffmpeg"), std::string::npos) << describe(p);
  EXPECT_FALSE(fs::exists(out / "trajectory.csv")) << "it simulated before failing";
}

TEST(CliExitCodes, HelpStillExits0) {
  EXPECT_EQ(snakesim({"--help"}).code, 0);
  EXPECT_EQ(snakesim({"run", "--help"}).code, 0);
}

// ---- 3: the validator's warnings, and the stated dt limit holds --------------------------------

TEST(CliValidate, WarningsGoToStderrAndExit0) {
  TempDir t("snakesim_exit_");
  const std::string scene = t.write("tilted.json", R"({"simulation": {"gravity": [1.7, 0, -9.66],
                                                       "dt": 0.003}})");
  const Proc p = snakesim({"validate", scene});
  EXPECT_EQ(p.code, 0) << describe(p);
  EXPECT_NE(p.err.find("warning: " + scene + ": simulation.gravity: "), std::string::npos)
      << describe(p);
  EXPECT_NE(p.err.find("warning: " + scene + ": simulation.dt: "), std::string::npos)
      << describe(p);
  const Proc dup = snakesim({"validate", t.write("dup.json", R"({"ground": {}, "ground": null})")});
  EXPECT_EQ(dup.code, 2) << describe(dup);
  EXPECT_NE(dup.err.find("ground: given more than once"), std::string::npos) << describe(dup);
}

// The limit the warning states (io::pd_stability_dt, 2.16 ms for the paper's snake) is where
// runs start to fail: 5 % below it the gait runs, 30 % above it the run blows up (exit 3).
TEST(CliValidate, StatedDtLimitSeparatesStableFromUnstableRuns) {
  TempDir t("snakesim_exit_");
  const Proc ok = snakesim({"run", kOpen, "--out", (t.path / "a").string(), "--dt", "0.00205",
                            "--duration", "3", "--quiet"});
  EXPECT_EQ(ok.code, 0) << describe(ok);
  EXPECT_EQ(ok.err.find("warning"), std::string::npos) << describe(ok);
  const Proc bad = snakesim({"run", kOpen, "--out", (t.path / "b").string(), "--dt", "0.0028",
                             "--duration", "3", "--quiet"});
  EXPECT_EQ(bad.code, 3) << describe(bad);
  EXPECT_NE(bad.err.find("warning: --dt 0.0028 s is above the stability limit"), std::string::npos)
      << describe(bad);
}

// ---- 1: the paper's ground by default --------------------------------------------------------

TEST(CliGround, SceneWithoutGroundStaysOnThePapersGround) {
  TempDir t("snakesim_exit_");
  const std::string scene = t.write("no_ground_key.json", "{}");
  const fs::path out = t.path / "out";
  const Proc p = snakesim({"run", scene, "--out", out.string(), "--duration", "2", "--quiet"});
  ASSERT_EQ(p.code, 0) << describe(p);
  const nlohmann::json s = nlohmann::json::parse(read_file(out / "summary.json"));
  // Before: the snake fell 19.5 m in 2 s with status ok. On the ground its CG stays at L_SC.
  EXPECT_NEAR(s["cg_end"][2].get<double>(), 0.0795, 2e-3) << s.dump();
  const std::string null_scene = t.write("null_ground.json", R"({"ground": null})");
  const Proc q = snakesim(
      {"run", null_scene, "--out", (t.path / "fall").string(), "--duration", "0.5", "--quiet"});
  ASSERT_EQ(q.code, 0) << describe(q);
  const nlohmann::json f = nlohmann::json::parse(read_file(t.path / "fall" / "summary.json"));
  EXPECT_NEAR(f["cg_end"][2].get<double>(), 0.0795 - 0.5 * 9.81 * 0.25, 1e-2) << f.dump();
}

// ---- 4: tools/test.sh sets its options and checks every ctest run ---------------------------

TEST(TestScript, SetsEveryOptionItReliesOnAndChecksEveryCtestRun) {
  const std::string text = read_file(kSource / "tools/test.sh");
  ASSERT_FALSE(text.empty());
  std::istringstream in(text);
  std::string line, command;
  int configures = 0;
  while (std::getline(in, line)) {
    if (line.rfind('#', line.find_first_not_of(' ')) == line.find_first_not_of(' ')) continue;
    command += line;
    if (!line.empty() && line.back() == '\\') continue;  // continued on the next line
    if (command.find("cmake -S") != std::string::npos) {
      ++configures;
      EXPECT_NE(command.find("-DSNAKESIM_BUILD_TESTS=ON"), std::string::npos) << command;
    }
    // ctest runs go through tools/ctest_checked.sh (ctest -N inside it is a listing).
    if (command.find("ctest ") != std::string::npos) {
      EXPECT_NE(command.find("tools/ctest_checked.sh"), std::string::npos) << command;
    }
    command.clear();
  }
  EXPECT_GE(configures, 2);
}

TEST(TestScript, CtestCheckFailsWhenNoTestRan) {
  TempDir t("snakesim_exit_");
  fs::create_directories(t.path / "none");
  fs::create_directories(t.path / "two");
  std::ofstream(t.path / "two" / "CTestTestfile.cmake")
      << "add_test(a \"/bin/true\")\nadd_test(b \"/bin/true\")\n";
  const std::string script = (kSource / "tools/ctest_checked.sh").string();
  const Proc none = spawn_wait("/bin/bash", {script, (t.path / "none").string()});
  EXPECT_NE(none.code, 0) << describe(none);
  EXPECT_NE(none.err.find("no tests"), std::string::npos) << describe(none);
  const Proc two = spawn_wait("/bin/bash", {script, (t.path / "two").string()});
  EXPECT_EQ(two.code, 0) << describe(two);
  EXPECT_NE(two.out.find("ran 2 of 2 tests"), std::string::npos) << describe(two);
  // A disabled test (GoogleTest's DISABLED_, a known open problem kept in the suite) is listed by
  // ctest -N but not run: it is counted as such, and ctest names it under "did not run".
  std::ofstream(t.path / "two" / "CTestTestfile.cmake", std::ios::app)
      << "set_tests_properties(b PROPERTIES DISABLED TRUE)\n";
  const Proc disabled = spawn_wait("/bin/bash", {script, (t.path / "two").string()});
  EXPECT_EQ(disabled.code, 0) << describe(disabled);
  EXPECT_NE(disabled.out.find("ran 1 of 1 tests"), std::string::npos) << describe(disabled);
  EXPECT_NE(disabled.out.find("(Disabled)"), std::string::npos) << describe(disabled);
}

}  // namespace
