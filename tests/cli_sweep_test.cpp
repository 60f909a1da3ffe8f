// End to end: `--set` on run and validate, and `snakesim sweep` (spawned from SNAKESIM_EXE):
// the same bytes for -j 1 and -j 2, the files it writes, failing cases as rows, resuming,
// a folder holding another sweep, SIGINT leaving complete rows, and bad sweep files.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/files.hpp"
#include "tests/support/process.hpp"
#include "tests/test_temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kExe = SNAKESIM_EXE;
const std::string kPaper = std::string(SNAKESIM_ASSETS) + "/scenes/paper.json";

struct Dir : snake::test::TempDir {
  Dir() : snake::test::TempDir("snakesim_cli_sweep_") {}
};

using snake::test::read_file;

// Starts snakesim (or `exe`) with stdout and stderr to `log`, without the launcher variables:
// a test run under mpirun must not turn these into MPI sweeps.
pid_t spawn(const std::vector<std::string>& args, const std::string& log,
            const std::string& exe = kExe) {
  snake::test::SpawnOptions o;
  o.env = snake::test::environment({}, {"OMPI_", "PMI", "SLURM_"});
  return snake::test::spawn_process(exe, args, log, o);
}

using snake::test::wait_code;

struct Proc {
  int code = -1;
  std::string out;  // stdout and stderr
};

Proc run(const std::vector<std::string>& args, const std::string& exe = kExe) {
  static Dir logs;
  static int n = 0;
  const std::string log = logs.file("log" + std::to_string(n++));
  Proc p;
  p.code = wait_code(spawn(args, log, exe));
  p.out = read_file(log);
  return p;
}

std::string sweep_file(const Dir& d, const std::string& name, double duration, int repeats,
                       const std::string& axes) {
  return d.write(name, R"({"scene": ")" + kPaper + R"(", "set": {"simulation.duration": )" +
                           std::to_string(duration) + R"(}, "axes": )" + axes + R"(, "repeats": )" +
                           std::to_string(repeats) + "}");
}

TEST(CliSet, RunAndValidateTakeSetAndNameItInErrors) {
  Dir d;
  Proc bad = run({"validate", kPaper, "--set", "snake.radius=-1", "--set", "gait.amplitude_deg=x"});
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--set snake.radius: must be > 0"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("--set gait.amplitude_deg: must be a number"), std::string::npos)
      << bad.out;
  Proc noeq = run({"run", kPaper, "--out", d.file("x"), "--set", "simulation.duration"});
  EXPECT_EQ(noeq.code, 2) << noeq.out;
  Proc ok =
      run({"run", kPaper, "--out", d.file("r"), "--quiet", "--set", "simulation.duration=0.25",
           "--set", "obstacle_field={\"type\": \"rows\", \"x0\": 8, \"count\": 3}"});
  ASSERT_EQ(ok.code, 0) << ok.out;
  const auto s = nlohmann::json::parse(read_file(d.file("r/summary.json")));
  EXPECT_DOUBLE_EQ(s["t_end"].get<double>(), 0.25);
  EXPECT_EQ(s["obstacles"].get<int>(), 13);
}

TEST(CliSweep, SameBytesForOneAndTwoThreadsFailingCasesAreRows) {
  Dir d;
  const std::string sw =
      sweep_file(d, "s.json", 0.4, 2,
                 R"({"gait.amplitude_deg": [25, 35, -5e400], "ground.friction": [0.05, -1]})");
  // -5e400 is no valid JSON number: the whole file is rejected
  Proc invalid_json = run({"sweep", sw, "--out", d.file("bad"), "--quiet"});
  EXPECT_EQ(invalid_json.code, 2) << invalid_json.out;
  const std::string good = sweep_file(
      d, "g.json", 0.4, 2, R"({"gait.amplitude_deg": [25, 35], "ground.friction": [0.05, -1]})");
  // Every row is written; the invalid cases make it exit 3 (issue 25).
  Proc a = run({"sweep", good, "--out", d.file("a"), "-j", "1"});
  ASSERT_EQ(a.code, 3) << a.out;
  EXPECT_NE(a.out.find("8/8 runs"), std::string::npos) << a.out;  // the progress line
  Proc b = run({"sweep", good, "--out", d.file("b"), "-j", "2", "--quiet", "--keep-runs"});
  ASSERT_EQ(b.code, 3) << b.out;
  for (const char* f : {"results.csv", "summary.csv"})
    EXPECT_EQ(read_file(d.file(std::string("a/") + f)), read_file(d.file(std::string("b/") + f)))
        << f;
  EXPECT_EQ(read_file(d.file("a/sweep.json")), read_file(d.file("b/sweep.json")));
  EXPECT_FALSE(fs::exists(d.file("a/runs")));
  EXPECT_TRUE(fs::exists(d.file("b/runs/case_000002_r1/trajectory.csv")));
  const std::string results = read_file(d.file("a/results.csv"));
  // the negative friction does not validate: its rows say so, the others ran
  EXPECT_NE(results.find("\n1,0,25,-1,invalid,invalid_scene,"), std::string::npos) << results;
  EXPECT_NE(results.find("axes.ground.friction: must be >= 0"), std::string::npos) << results;
  EXPECT_NE(results.find("\n2,1,35,0.05,ok,completed,"), std::string::npos) << results;
  const std::string timing = read_file(d.file("a/timing.csv"));
  EXPECT_EQ(timing.rfind("case,repeat,wall_seconds,rank\n0,0,", 0), 0u) << timing;
  // rerun on the same folder: nothing to do, the same bytes
  Proc again = run({"sweep", good, "--out", d.file("a"), "--quiet"});
  ASSERT_EQ(again.code, 3) << again.out;
  EXPECT_EQ(read_file(d.file("a/results.csv")), results);
  // a torn results.csv: the complete rows stay, the rest run again
  std::ofstream(d.file("b/results.csv"), std::ios::binary | std::ios::trunc)
      << results.substr(0, results.find("\n3,0,") + 8);
  Proc resumed = run({"sweep", good, "--out", d.file("b"), "-j", "2"});
  ASSERT_EQ(resumed.code, 3) << resumed.out;
  EXPECT_NE(resumed.out.find("6 complete from an earlier run"), std::string::npos) << resumed.out;
  EXPECT_EQ(read_file(d.file("b/results.csv")), results);
  EXPECT_EQ(read_file(d.file("b/summary.csv")), read_file(d.file("a/summary.csv")));
  // two axes: a heat map of the mean, with its data
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    Proc plot = run({"plot-sweep", d.file("a")});
    ASSERT_EQ(plot.code, 0) << plot.out;
    for (const char* ext : {".png", ".svg", ".pdf"})
      EXPECT_GT(fs::file_size(d.file(std::string("a/sweep_plot") + ext)), 1000u) << ext;
    const std::string csv = read_file(d.file("a/sweep_plot.csv"));
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "gait.amplitude_deg,ground.friction,x,y,repeats,distance_mean");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);  // header + 4 cases
    EXPECT_NE(csv.find("\n25,-1,25,1,0,NaN\n"), std::string::npos)
        << csv;  // the invalid case: no data
    Proc none = run({"plot-sweep", d.file("nothing_here")});
    EXPECT_EQ(none.code, 2) << none.out;
    EXPECT_NE(none.out.find("summary.csv: cannot open file"), std::string::npos) << none.out;
  }
  // another sweep into that folder is refused
  Proc other = run({"sweep", good, "--out", d.file("a"), "--set", "gait.ramp_time=1"});
  EXPECT_EQ(other.code, 2) << other.out;
  EXPECT_NE(other.out.find("holds a different sweep"), std::string::npos) << other.out;
}

// results.csv's cell `column` of the row that starts with `prefix` (e.g. "0,0,").
std::string cell(const std::string& csv, const std::string& prefix, const std::string& column) {
  std::istringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  const std::vector<std::string> h = snake::test::csv_fields(header);
  const size_t k = static_cast<size_t>(std::find(h.begin(), h.end(), column) - h.begin());
  while (std::getline(lines, line))
    if (line.rfind(prefix, 0) == 0) {
      const std::vector<std::string> f = snake::test::csv_fields(line);
      return k < f.size() ? f[k] : "";
    }
  return "";
}

// cost_of_transport comes from each run's energy ledger: the number summary.json of the same
// scene run by `snakesim run` has (and the case's own summary.json with --keep-runs), whether
// the case ran with or without its run folder.
TEST(CliSweep, CostOfTransportIsTheRunsLedger) {
  Dir d;
  const std::string sw = sweep_file(d, "c.json", 1.0, 1, R"({"gait.amplitude_deg": [30, 40]})");
  Proc plain = run({"sweep", sw, "--out", d.file("plain"), "-j", "1", "--quiet"});
  ASSERT_EQ(plain.code, 0) << plain.out;
  Proc kept = run({"sweep", sw, "--out", d.file("kept"), "-j", "2", "--quiet", "--keep-runs"});
  ASSERT_EQ(kept.code, 0) << kept.out;
  const std::string results = read_file(d.file("plain/results.csv"));
  EXPECT_EQ(read_file(d.file("kept/results.csv")), results);
  Proc single = run({"run", kPaper, "--out", d.file("run"), "--quiet", "--set",
                     "simulation.duration=1", "--set", "gait.amplitude_deg=30"});
  ASSERT_EQ(single.code, 0) << single.out;
  const double expected =
      nlohmann::json::parse(read_file(d.file("run/summary.json")))["cost_of_transport"]
          .get<double>();
  const double cot0 = std::strtod(cell(results, "0,0,", "cost_of_transport").c_str(), nullptr);
  ASSERT_TRUE(std::isfinite(cot0)) << results;
  EXPECT_GT(cot0, 0.01);
  EXPECT_LT(cot0, 100.0);
  EXPECT_NEAR(cot0, expected, 1e-12 * expected) << results;
  for (const char* c : {"0", "1"}) {
    const double in_row =
        std::strtod(cell(results, std::string(c) + ",0,", "cost_of_transport").c_str(), nullptr);
    const auto s = nlohmann::json::parse(
        read_file(d.file(std::string("kept/runs/case_00000") + c + "_r0/summary.json")));
    EXPECT_NEAR(in_row, s["cost_of_transport"].get<double>(), 1e-12 * in_row) << c;
  }
  // A larger amplitude is another number (the column is not a constant).
  const double cot1 = std::strtod(cell(results, "1,0,", "cost_of_transport").c_str(), nullptr);
  EXPECT_GT(std::abs(cot1 - cot0), 1e-3 * cot0) << results;
}

// A sweep case is its scene run alone (issue 25): the kept run's trajectory.csv has the bytes of
// `snakesim run` with the case's values, and a perturbed repeat's own scene.json reruns to the
// same bytes.
TEST(CliSweep, ACaseIsItsSceneRunAlone) {
  Dir d;
  const std::string sw =
      d.write("e.json", R"({"scene": ")" + kPaper +
                            R"(", "set": {"simulation.duration": 1}, "axes": )"
                            R"({"gait.amplitude_deg": [30]}, "repeats": 2, )"
                            R"("perturb": {"position_m": 1e-3, "heading_deg": 0.1}})");
  Proc kept = run({"sweep", sw, "--out", d.file("kept"), "-j", "2", "--quiet", "--keep-runs"});
  ASSERT_EQ(kept.code, 0) << kept.out;
  Proc single = run({"run", kPaper, "--out", d.file("run"), "--quiet", "--set",
                     "simulation.duration=1", "--set", "gait.amplitude_deg=30"});
  ASSERT_EQ(single.code, 0) << single.out;
  const std::string r0 = read_file(d.file("kept/runs/case_000000_r0/trajectory.csv"));
  ASSERT_GT(r0.size(), 1000u);
  EXPECT_EQ(r0, read_file(d.file("run/trajectory.csv")));
  Proc again =
      run({"run", d.file("kept/runs/case_000000_r1/scene.json"), "--out", d.file("r1"), "--quiet"});
  ASSERT_EQ(again.code, 0) << again.out;
  const std::string r1 = read_file(d.file("kept/runs/case_000000_r1/trajectory.csv"));
  EXPECT_NE(r1, r0);  // the perturbation acts
  EXPECT_EQ(read_file(d.file("r1/trajectory.csv")), r1);
}

// A case whose run folder cannot be written (here: a 100 KiB file size limit that the 3 s
// case's trajectory.csv exceeds) is a row with status error and stop_reason write_failed; the
// cases after it still run, and the sweep exits 3 at the end (a case did not complete).
TEST(CliSweep, AWriteFailureStopsOnlyItsCase) {
  Dir d;
  const std::string sw =
      d.write("w.json",
              R"({"scene": ")" + kPaper + R"(", "axes": {"simulation.duration": [3, 0.3, 0.2]}})");
  const std::string out = d.file("w");
  Proc p = run({"-c", "trap '' XFSZ; ulimit -f 100; exec \"$0\" \"$@\"", kExe, "sweep", sw, "--out",
                out, "-j", "1", "--quiet", "--keep-runs"},
               "/bin/bash");
  EXPECT_EQ(p.code, 3) << p.out;
  const std::string results = read_file(out + "/results.csv");
  EXPECT_EQ(cell(results, "0,0,", "status"), "error") << results;
  EXPECT_EQ(cell(results, "0,0,", "stop_reason"), "write_failed") << results;
  EXPECT_NE(results.find("case_000000_r0/trajectory.csv: write failed: File too large"),
            std::string::npos)
      << results;
  for (const char* c : {"1,0,", "2,0,"}) {
    EXPECT_EQ(cell(results, c, "status"), "ok") << results;
    EXPECT_EQ(cell(results, c, "stop_reason"), "completed") << results;
  }
  EXPECT_TRUE(fs::exists(out + "/runs/case_000002_r0/trajectory.csv"));
}

TEST(CliSweep, BadSweepFilesExit2) {
  Dir d;
  Proc typo = run({"sweep", sweep_file(d, "t.json", 0.1, 1, R"({"gait.amplitud_deg": [20]})"),
                   "--out", d.file("t")});
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.out.find("t.json: axes.gait.amplitud_deg: not a field of the scene"),
            std::string::npos)
      << typo.out;
  Proc base = run({"sweep", sweep_file(d, "b.json", -1, 1, "{}"), "--out", d.file("b")});
  EXPECT_EQ(base.code, 2);
  EXPECT_NE(base.out.find("--set simulation.duration: must be > 0"), std::string::npos) << base.out;
  Proc file = run({"sweep", d.write("f.json", "{\"scene\": 3}"), "--out", d.file("f")});
  EXPECT_EQ(file.code, 2);
  EXPECT_NE(file.out.find("f.json: scene: must be a file name"), std::string::npos) << file.out;
}

TEST(CliSweep, SigintLeavesCompleteRowsAndRerunFinishes) {
  Dir d;
  const std::string sw = sweep_file(d, "s.json", 2.0, 1,
                                    R"({"gait.amplitude_deg": [20, 24, 28, 32, 36, 40, 44, 48]})");
  const std::string out = d.file("o");
  const pid_t pid = spawn({"sweep", sw, "--out", out, "-j", "1", "--quiet"}, d.file("log"));
  // results.csv appears after the first rows (rewritten at most once a second)
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out + "/results.csv") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGINT);
  const int code = wait_code(pid);
  const std::string part = read_file(out + "/results.csv");
  Proc full = run({"sweep", sw, "--out", d.file("full"), "-j", "2", "--quiet"});
  ASSERT_EQ(full.code, 0) << full.out;
  const std::string all = read_file(d.file("full/results.csv"));
  if (code == 0) GTEST_SKIP() << "the sweep finished before SIGINT arrived";
  EXPECT_EQ(code, 130) << read_file(d.file("log"));
  // every row written is complete and one of the full sweep's; at least one, not all
  ASSERT_EQ(part.back(), '\n');
  std::istringstream lines(part);
  std::string line;
  int rows = -1;
  while (std::getline(lines, line)) {
    EXPECT_NE(all.find(line + "\n"), std::string::npos) << line;
    ++rows;
  }
  EXPECT_GE(rows, 1);
  EXPECT_LT(rows, 8);
  Proc rest = run({"sweep", sw, "--out", out, "-j", "2", "--quiet"});
  ASSERT_EQ(rest.code, 0) << rest.out;
  EXPECT_EQ(read_file(out + "/results.csv"), all);
  // one axis: the line with std bars over the repeats (here one repeat: std 0)
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    Proc plot =
        run({"plot-sweep", out, "--bars", "std", "--metric", "x_cg_end", "--out", d.file("fig")});
    ASSERT_EQ(plot.code, 0) << plot.out;
    const std::string csv = read_file(d.file("fig/sweep_plot.csv"));
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "gait.amplitude_deg,x,repeats,x_cg_end_mean,x_cg_end_std,x_cg_end_min,x_cg_end_max");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
    EXPECT_NE(csv.find("\n20,20,1,"), std::string::npos) << csv;  // evenly spaced: at its value
    EXPECT_TRUE(fs::exists(d.file("fig/sweep_plot.pdf")));
  }
}

}  // namespace
