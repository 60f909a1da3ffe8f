// Hostile conditions for sweeps and the figures (issue 26 and the sweep items of issue 25):
// failed rewrites keep the old files, a locked folder is refused, planted symlinks are
// replaced, invalid or failed cases are exit 3 and counted, resumes keyed on the scene, bad
// CSVs for plot are exit 2, -j beyond the system's threads runs on fewer.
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

// ---- issue 26 (second round) and the sweep items of issue 25 ------------------------------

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
