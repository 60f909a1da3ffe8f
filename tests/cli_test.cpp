// End to end: spawns the built snakesim (SNAKESIM_EXE) and checks the command line, scene and
// output contract (README.md, "Commands" and "Outputs"): validate's exit codes and messages, run's
// files (header, rows, precision, summary fields), the overrides, determinism, and runs that stop
// early or are interrupted. Frames and video: cli_frames_test.cpp; --help: cli_help_test.cpp.
#include "tests/support/cli.hpp"

namespace {

using namespace snake::test::cli;
namespace fs = std::filesystem;
using nlohmann::json;

// ---- validate -----------------------------------------------------------------------------

TEST(CliValidate, AcceptsEveryShippedScene) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(kScenes)) {
    if (e.path().extension() != ".json") continue;
    ++count;
    const Proc p = run({"validate", e.path().string()});
    EXPECT_EQ(p.code, 0) << e.path() << "\n" << describe(p);
    EXPECT_TRUE(p.err.empty()) << e.path() << "\n" << describe(p);
  }
  EXPECT_GE(count, 3);
}

const char* kGarbageObj = "this is not a mesh\n\x01\x02\x03 v v v f f f\n";

struct BadScene {
  const char* name;
  const char* text;                 // nullptr: the scene file does not exist
  std::vector<const char*> fields;  // what each stderr line names after "<file>: ", in order
};

// One case per class of problem. Each line on stderr must begin with the scene's path and
// then name the field ("" for file-level problems, where the message is given instead).
const std::vector<BadScene> kBadScenes = {
    {"MissingFile", nullptr, {"cannot open file"}},
    {"EmptyFile", "", {"empty file"}},
    {"InvalidJson", "{\"snake\": {\"links\": 11,,}}", {"line 1, column "}},
    {"WrongType", R"({"snake": {"radius": "thick"}})", {"snake.radius: must be a number"}},
    {"NegativeRadius", R"({"snake": {"radius": -0.1}})", {"snake.radius: must be > 0"}},
    {"UnknownField", R"({"snake": {"colour": "green"}})", {"snake.colour: unknown field"}},
    {"UnknownTopLevelField", R"({"wind": 3})", {"wind: unknown field"}},
    {"UnknownShape",
     R"({"obstacles": [{"shape": "cone", "center": [3, 3], "radius": 0.1}]})",
     {"obstacles[0].shape: unknown shape"}},
    {"UnknownGait", R"({"gait": {"type": "slithering"}})", {"gait.type: unknown gait type"}},
    {"UnreadableMesh",
     R"({"obstacles": [{"shape": "mesh", "file": "rock.obj", "center": [3, 3]}]})",
     {"obstacles[0].file: "}},
    {"MissingMesh",
     R"({"obstacles": [{"shape": "mesh", "file": "nope.obj", "center": [3, 3]}]})",
     {"obstacles[0].file: "}},
    {"BelowGround",
     R"({"ground": {}, "snake": {"start": {"height": -0.05}}})",
     {"snake.start.height: snake starts below the ground"}},
    {"InsideObstacle",
     R"({"obstacles": [{"center": [3, 3], "radius": 0.1},
                                         {"center": [0.4, 0.05], "radius": 0.1}]})",
     {"obstacles[1].center: snake starts inside this obstacle"}},
    {"SeveralProblems",
     R"({"snake": {"radius": 0, "links": 0}, "simulation": {"dt": -1}})",
     {"snake.links: must be >= 1", "snake.radius: must be > 0", "simulation.dt: must be > 0"}},
};

TEST(CliValidate, BadScenesExit2WithOneLinePerProblem) {
  for (const BadScene& c : kBadScenes) {
    SCOPED_TRACE(c.name);
    TempDir dir;
    dir.write("rock.obj", kGarbageObj);
    const std::string path =
        c.text ? dir.write(std::string(c.name) + ".json", c.text) : dir.file("absent.json");
    const Proc p = run({"validate", path});
    EXPECT_EQ(p.code, 2) << describe(p);
    const std::vector<std::string> lines = lines_of(p.err);
    ASSERT_EQ(lines.size(), c.fields.size()) << describe(p);
    std::multiset<std::string> got, want;
    for (size_t i = 0; i < lines.size(); ++i) {
      // "<file>: <field>: <message>" with the file as given on the command line.
      ASSERT_EQ(lines[i].rfind(path + ": ", 0), 0u) << lines[i];
      const std::string rest = lines[i].substr(path.size() + 2);
      bool matched = false;
      for (const char* f : c.fields) matched = matched || rest.rfind(f, 0) == 0;
      EXPECT_TRUE(matched) << "unexpected line: " << lines[i];
    }
    for (const char* f : c.fields) {
      bool found = false;
      for (const std::string& l : lines) found = found || l.find(f) != std::string::npos;
      EXPECT_TRUE(found) << "no line names \"" << f << "\"\n" << p.err;
    }
    EXPECT_EQ(p.out.find(": ok"), std::string::npos) << p.out;
  }
}

// ---- run: bad input leaves nothing behind --------------------------------------------------

TEST(CliRun, BadSceneExitsNonZeroAndWritesNothing) {
  // A few classes of the table above (each process costs time under the sanitizers).
  const std::set<std::string> picked{"MissingFile",    "InvalidJson",    "UnknownField",
                                     "UnreadableMesh", "InsideObstacle", "SeveralProblems"};
  for (const BadScene& c : kBadScenes) {
    if (!picked.count(c.name)) continue;
    SCOPED_TRACE(c.name);
    TempDir dir;
    dir.write("rock.obj", kGarbageObj);
    const std::string path = c.text ? dir.write("scene.json", c.text) : dir.file("absent.json");
    const fs::path out = dir.path / "out";
    const Proc p = run({"run", path, "--out", out.string(), "--quiet"});
    EXPECT_NE(p.code, 0) << describe(p);
    EXPECT_NE(p.err.find(path + ": "), std::string::npos) << describe(p);
    EXPECT_TRUE(files_in(out).empty()) << joined(files_in(out));
  }
}

TEST(CliRun, BadOptionsExitNonZeroNamingTheOptionAndWriteNothing) {
  const std::string scene = kScenes + "/open_ground.json";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--dt", "0"}, "--dt"},
      {{"--duration", "-1"}, "--duration"},
      {{"--sample-rate", "nan"}, "--sample-rate"},
      {{"--duration", "abc"}, "--duration"},
      {{"--width", "-5"}, "--width"},
      {{"--frames", "--camera", "fisheye"}, "--camera"},
      {{"--no-such-option"}, "--no-such-option"},
  };
  for (const auto& [opts, name] : cases) {
    SCOPED_TRACE(opts.front() + (opts.size() > 1 ? " " + opts.back() : ""));
    TempDir dir;
    const fs::path out = dir.path / "out";
    std::vector<std::string> args{"run", scene, "--out", out.string(), "--quiet"};
    args.insert(args.end(), opts.begin(), opts.end());
    const Proc p = run(args);
    EXPECT_NE(p.code, 0) << describe(p);
    EXPECT_NE(p.err.find(name), std::string::npos) << describe(p);
    EXPECT_TRUE(files_in(out).empty()) << joined(files_in(out));
  }
}

TEST(CliRun, UnwritableOutFolderFailsWithMessage) {
  TempDir dir;
  const std::string blocker = dir.write("a_file", "x");
  const Proc p = run({"run", kScenes + "/open_ground.json", "--out", blocker + "/out", "--duration",
                      "0.01", "--quiet"});
  EXPECT_NE(p.code, 0) << describe(p);
  EXPECT_NE(p.err.find(blocker), std::string::npos) << describe(p);
}

// ---- run: the outputs ---------------------------------------------------------------------

TEST(CliRun, ShortRunWritesTheContractsFiles) {
  TempDir dir;
  const fs::path out = dir.path / "out";  // does not exist yet: run creates it
  const Proc p = run({"run", kScenes + "/open_ground.json", "--out", out.string(), "--duration",
                      "0.5", "--quiet"});
  ASSERT_EQ(p.code, 0) << describe(p);
  expect_no_temporaries(out);
  const int n = 11;

  // trajectory.csv: the header, 51 rows at 100 Hz from t = 0 to t = 0.5, full precision.
  const Csv traj = read_csv((out / "trajectory.csv").string());
  EXPECT_EQ(traj.header_line, trajectory_header(n));
  ASSERT_EQ(traj.rows.size(), 51u);
  expect_complete_rows(traj, n);
  for (size_t r = 0; r < traj.rows.size(); ++r)
    EXPECT_NEAR(num(traj.rows[r][0]), 0.01 * static_cast<double>(r), 1e-12) << "row " << r + 1;
  EXPECT_EQ(traj.rows.front()[0], "0");
  EXPECT_EQ(traj.rows.back()[0], "0.5");
  int full = 0, total = 0;
  for (const auto& row : traj.rows)
    for (size_t k = 1; k < row.size(); ++k, ++total) full += significant_digits(row[k]) >= 16;
  EXPECT_GT(full, total / 2) << "most positions should need (and have) 16-17 digits";
  // Euler parameters of unit length; the CG at the start is the scene's position at rest.
  for (const auto& row : traj.rows)
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += std::pow(num(row[4 + 7 * i + 3 + k]), 2);
      EXPECT_NEAR(std::sqrt(s), 1.0, 1e-9);
    }
  EXPECT_NEAR(num(traj.rows[0][1]), 0.0, 1e-12);
  EXPECT_NEAR(num(traj.rows[0][2]), 0.0, 1e-12);

  // events.csv: the header and well-formed rows.
  const Csv ev = read_csv((out / "events.csv").string());
  EXPECT_EQ(ev.header_line, "t,kind,link,target");
  const std::set<std::string> kinds{"contact_close", "contact_open", "stick", "slip", "impact"};
  for (const auto& row : ev.rows) {
    ASSERT_EQ(row.size(), 4u);
    const double t = num(row[0]);
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 0.5 + 1e-12);
    EXPECT_TRUE(kinds.count(row[1])) << row[1];
    const int link = std::atoi(row[2].c_str());
    EXPECT_GE(link, 1);
    EXPECT_LE(link, n);
    EXPECT_TRUE(row[3] == "ground_front" || row[3] == "ground_rear") << row[3];
  }

  // summary.json: the contract's fields, consistent with the trajectory.
  const json s = read_json((out / "summary.json").string());
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s.value("status", ""), "ok");
  ASSERT_TRUE(s.contains("steps") && s["steps"].is_number_integer()) << s.dump(2);
  EXPECT_EQ(s["steps"].get<long>(), 500);
  for (const char* k : {"wall_seconds", "max_penetration", "max_joint_gap"}) {
    ASSERT_TRUE(s.contains(k) && s[k].is_number()) << k << "\n" << s.dump(2);
    EXPECT_GE(s[k].get<double>(), 0.0) << k;
  }
  EXPECT_LT(s["max_penetration"].get<double>(), 1e-3);
  EXPECT_LT(s["max_joint_gap"].get<double>(), 1e-6);
  ASSERT_TRUE(s.contains("solver") && s["solver"].is_object()) << s.dump(2);
  for (const char* k : {"max_residual", "mean_iterations", "unconverged_steps"})
    ASSERT_TRUE(s["solver"].contains(k) && s["solver"][k].is_number()) << k << "\n" << s.dump(2);
  EXPECT_TRUE(s["solver"]["unconverged_steps"].is_number_integer());
  EXPECT_GE(s["solver"]["mean_iterations"].get<double>(), 0.0);
  for (const char* k : {"cg_start", "cg_end"}) {
    ASSERT_TRUE(s.contains(k) && s[k].is_array() && s[k].size() == 3) << k << "\n" << s.dump(2);
    const auto& row = std::string(k) == "cg_start" ? traj.rows.front() : traj.rows.back();
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(s[k][c].get<double>(), num(row[1 + c]), 1e-12) << k << "[" << c << "]";
  }
}

TEST(CliRun, OverridesDurationDtAndSampleRate) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  // 0.33 s at 10 Hz: rows at 0, 0.1, 0.2, 0.3 and the final time 0.33; 165 steps of 2 ms.
  const Proc p = run({"run", kScenes + "/open_ground.json", "--out", out.string(), "--duration",
                      "0.33", "--dt", "0.002", "--sample-rate", "10", "--quiet"});
  ASSERT_EQ(p.code, 0) << describe(p);
  const Csv traj = read_csv((out / "trajectory.csv").string());
  expect_complete_rows(traj, 11);
  ASSERT_EQ(traj.rows.size(), 5u);
  const double want[] = {0.0, 0.1, 0.2, 0.3, 0.33};
  for (size_t r = 0; r < 5; ++r) EXPECT_NEAR(num(traj.rows[r][0]), want[r], 1e-12) << r;
  const json s = read_json((out / "summary.json").string());
  EXPECT_EQ(s.value("steps", -1L), 165);
  EXPECT_DOUBLE_EQ(s.value("dt", 0.0), 0.002);
  EXPECT_DOUBLE_EQ(s.value("duration", 0.0), 0.33);
  EXPECT_NEAR(s.value("t_end", 0.0), 0.33, 1e-12);
}

TEST(CliRun, RerunReplacesOutputsInPlace) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  const std::string scene = kScenes + "/open_ground.json";
  ASSERT_EQ(run({"run", scene, "--out", out.string(), "--duration", "0.2", "--quiet"}).code, 0);
  ASSERT_EQ(run({"run", scene, "--out", out.string(), "--duration", "0.1", "--quiet"}).code, 0);
  EXPECT_EQ(read_csv((out / "trajectory.csv").string()).rows.size(), 11u);
  EXPECT_EQ(read_json((out / "summary.json").string()).value("steps", -1L), 100);
  expect_no_temporaries(out);
}

TEST(CliRun, SameSceneTwiceGivesIdenticalFiles) {
  TempDir dir;
  const std::string scene = kScenes + "/paper.json";
  std::string traj[2], events[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir.path / ("out" + std::to_string(k));
    const Proc p = run({"run", scene, "--out", out.string(), "--duration", "1", "--quiet"});
    ASSERT_EQ(p.code, 0) << describe(p);
    traj[k] = read_file((out / "trajectory.csv").string());
    events[k] = read_file((out / "events.csv").string());
  }
  EXPECT_EQ(lines_of(traj[0]).size(), 102u);
  EXPECT_GT(lines_of(events[0]).size(), 1u) << "expected some contact events in 1 s";
  EXPECT_TRUE(traj[0] == traj[1]) << "trajectory.csv differs between two runs";
  EXPECT_TRUE(events[0] == events[1]) << "events.csv differs between two runs";
}

// ---- run: runs that go wrong -------------------------------------------------------------

// Gains of 1e12 with a 10 ms step: the explicit PD torques overshoot and the chain blows up
// within a few steps (non-finite state or joint gap, whichever the engine sees first).
const char* kBlowUpScene = R"({
  "control": { "kp_h": 1e12, "kd_h": 1e10, "kp_v": 1e12, "kd_v": 1e10 },
  "simulation": { "duration": 5.0, "dt": 0.01, "sample_rate": 100 }
})";

TEST(CliRun, BlowUpStopsWithReasonTimeAndCompleteRows) {
  TempDir dir;
  const std::string scene = dir.write("blowup.json", kBlowUpScene);
  const fs::path out = dir.path / "out";
  const Proc p = run({"run", scene, "--out", out.string(), "--quiet"});
  EXPECT_NE(p.code, 0) << describe(p);
  EXPECT_NE(p.code, 130) << describe(p);
  EXPECT_NE(p.err.find("stopped"), std::string::npos) << describe(p);
  EXPECT_NE(p.err.find("t = "), std::string::npos) << describe(p);
  expect_no_temporaries(out);

  const json s = read_json((out / "summary.json").string());
  EXPECT_EQ(s.value("status", ""), "stopped") << s.dump(2);
  const std::string reason = s.value("stop_reason", "");
  EXPECT_TRUE(reason == "non_finite_state" || reason == "joint_gap_exceeded" ||
              reason == "penetration_exceeded" || reason == "solver_unconverged")
      << s.dump(2);
  const std::string message = s.value("message", "");
  EXPECT_FALSE(message.empty());
  EXPECT_NE(p.err.find(message), std::string::npos) << "stderr should carry the summary's message";
  const double t_end = s.value("t_end", -1.0);
  EXPECT_GE(t_end, 0.0);
  EXPECT_LT(t_end, 5.0);

  const Csv traj = read_csv((out / "trajectory.csv").string());
  EXPECT_EQ(traj.header_line, trajectory_header(11));
  ASSERT_FALSE(traj.rows.empty());
  expect_complete_rows(traj, 11);
  EXPECT_LE(num(traj.rows.back()[0]), t_end + 1e-12);
  EXPECT_EQ(read_file((out / "events.csv").string()).rfind("t,kind,link,target\n", 0), 0u);
}

TEST(CliRun, SigintEndsALongRunCleanly) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  const pid_t pid = spawn(
      {"run", kScenes + "/open_ground.json", "--out", out.string(), "--duration", "600", "--quiet"},
      dir.file("stdout"), dir.file("stderr"));
  ASSERT_GT(pid, 0);
  // Wait until the run loop has started (the trajectory's temporary file exists).
  const auto t0 = std::chrono::steady_clock::now();
  auto started = [&] {
    for (const std::string& f : files_in(out))
      if (f.rfind("trajectory.csv.tmp", 0) == 0) return true;
    return false;
  };
  while (!started() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  const auto t_sig = std::chrono::steady_clock::now();
  int status = 0;
  pid_t done = 0;
  while ((done = ::waitpid(pid, &status, WNOHANG)) == 0 &&
         std::chrono::steady_clock::now() - t_sig < std::chrono::seconds(10))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_sig).count();
  if (done == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    FAIL() << "still running 10 s after SIGINT";
  }
  ASSERT_EQ(done, pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_file(dir.file("stderr"));
  EXPECT_LT(waited, 1.0);
  EXPECT_NE(read_file(dir.file("stderr")).find("interrupted"), std::string::npos);
  expect_no_temporaries(out);

  const json s = read_json((out / "summary.json").string());
  EXPECT_EQ(s.value("status", ""), "stopped") << s.dump(2);
  EXPECT_EQ(s.value("stop_reason", ""), "interrupted") << s.dump(2);
  const double t_end = s.value("t_end", -1.0);
  EXPECT_GT(t_end, 0.0);
  EXPECT_LT(t_end, 600.0);
  const Csv traj = read_csv((out / "trajectory.csv").string());
  EXPECT_EQ(traj.header_line, trajectory_header(11));
  ASSERT_GE(traj.rows.size(), 2u);
  expect_complete_rows(traj, 11);
  EXPECT_NEAR(num(traj.rows.back()[0]), t_end, 1e-9) << "the last row is the final state";
  EXPECT_EQ(read_file((out / "events.csv").string()).rfind("t,kind,link,target\n", 0), 0u);
}

}  // namespace
