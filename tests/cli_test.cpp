// End to end: spawns the built snakesim (SNAKESIM_EXE) and checks the command line, scene and
// output contract (README.md, "Commands" and "Outputs"): validate's exit codes and messages, run's
// files (header, rows, precision, summary fields), the overrides, determinism, runs that stop early
// or are interrupted, frames and video, and --help.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/png_header.hpp"
#include "tests/support/files.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kExe = SNAKESIM_EXE;
const std::string kScenes = std::string(SNAKESIM_ASSETS) + "/scenes";

// ---- helpers: temp folders, files, processes -------------------------------------------

struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::path(::testing::TempDir()) / "snakesim_cli_XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      ADD_FAILURE() << "mkdtemp(" << tmpl << "): " << std::strerror(errno);
    }
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name, std::ios::binary) << text;
    return file(name);
  }
};

using snake::test::read_file;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// Lines of a text file; a final newline does not make an empty last line.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> l = split(text, '\n');
  if (!l.empty() && l.back().empty()) l.pop_back();
  return l;
}

struct Proc {
  int code = -1;  // exit status, or 128 + signal when killed
  std::string out, err;
};

// Starts snakesim with `args`, stdout and stderr to files in `io_dir`, stdin from /dev/null.
pid_t spawn(const std::vector<std::string>& args, const std::string& out_file,
            const std::string& err_file, const std::vector<std::string>& extra_env = {}) {
  std::vector<std::string> env_s;
  for (char** e = environ; *e != nullptr; ++e) env_s.push_back(*e);
  for (const std::string& x : extra_env) {
    const std::string key = x.substr(0, x.find('=') + 1);
    bool merged = false;
    for (std::string& e : env_s)
      if (e.rfind(key, 0) == 0) {  // an existing LSAN_OPTIONS etc.: append ours
        e += ":" + x.substr(key.size());
        merged = true;
      }
    if (!merged) env_s.push_back(x);
  }
  std::vector<char*> envp;
  for (std::string& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_s{kExe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, kExe.c_str(), &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    ADD_FAILURE() << "posix_spawn(" << kExe << "): " << std::strerror(rc);
    return -1;
  }
  return pid;
}

int wait_code(pid_t pid) {
  int status = 0;
  if (pid <= 0 || ::waitpid(pid, &status, 0) != pid) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// Runs snakesim to completion. Its stdout/stderr go to files in a folder of their own, so
// they never land in an output folder under test.
Proc run(const std::vector<std::string>& args, const std::vector<std::string>& extra_env = {}) {
  static TempDir io_dir;
  static int counter = 0;
  const std::string base = io_dir.file("p" + std::to_string(counter++));
  Proc p;
  p.code = wait_code(spawn(args, base + ".out", base + ".err", extra_env));
  p.out = read_file(base + ".out");
  p.err = read_file(base + ".err");
  return p;
}

std::string describe(const Proc& p) {
  return "exit " + std::to_string(p.code) + "\n--- stdout:\n" + p.out + "--- stderr:\n" + p.err;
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

// ---- helpers: the output files ---------------------------------------------------------

std::string trajectory_header(int n) {
  std::string h = "t,x_cg,y_cg,z_cg";
  for (int i = 1; i <= n; ++i) {
    const std::string k = std::to_string(i);
    h += ",x_" + k + ",y_" + k + ",z_" + k + ",e0_" + k + ",e1_" + k + ",e2_" + k + ",e3_" + k;
  }
  return h;
}

struct Csv {
  std::string header;
  std::vector<std::vector<std::string>> rows;
};

Csv read_csv(const std::string& path) {
  Csv c;
  const std::vector<std::string> l = lines_of(read_file(path));
  if (l.empty()) return c;
  c.header = l[0];
  for (size_t i = 1; i < l.size(); ++i) c.rows.push_back(split(l[i], ','));
  return c;
}

double num(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  EXPECT_TRUE(!s.empty() && end == s.c_str() + s.size()) << "not a number: \"" << s << "\"";
  return v;
}

// A number written as "%.17g" prints as itself again, and reads back to the same double.
bool is_full_precision(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) return false;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return s == buf;
}

int significant_digits(const std::string& s) {
  int d = 0;
  bool leading = true;
  for (char c : s) {
    if (c == 'e' || c == 'E') break;
    if (c < '0' || c > '9') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++d;
  }
  return d;
}

// Every trajectory row has the header's column count and numbers only; t rises strictly.
void expect_complete_rows(const Csv& c, int n) {
  const size_t cols = 4 + 7 * static_cast<size_t>(n);
  double t_prev = -1.0;
  for (size_t r = 0; r < c.rows.size(); ++r) {
    ASSERT_EQ(c.rows[r].size(), cols) << "row " << r + 1;
    for (const std::string& v : c.rows[r]) {
      ASSERT_TRUE(is_full_precision(v)) << "row " << r + 1 << ": \"" << v << "\"";
      ASSERT_TRUE(std::isfinite(num(v))) << "row " << r + 1;
    }
    const double t = num(c.rows[r][0]);
    ASSERT_GT(t, t_prev) << "row " << r + 1;
    t_prev = t;
  }
}

json read_json(const std::string& path) {
  const std::string text = read_file(path);
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  EXPECT_FALSE(j.is_discarded()) << path << " is not JSON:\n" << text;
  return j;
}

// The files a run writes, and nothing half written beside them.
void expect_no_temporaries(const fs::path& dir) {
  for (const std::string& f : files_in(dir)) {
    EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
    EXPECT_EQ(f.find(".part-"), std::string::npos) << f;
  }
}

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
  EXPECT_EQ(traj.header, trajectory_header(n));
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
  EXPECT_EQ(ev.header, "t,kind,link,target");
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
  EXPECT_EQ(traj.header, trajectory_header(11));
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
  EXPECT_EQ(traj.header, trajectory_header(11));
  ASSERT_GE(traj.rows.size(), 2u);
  expect_complete_rows(traj, 11);
  EXPECT_NEAR(num(traj.rows.back()[0]), t_end, 1e-9) << "the last row is the final state";
  EXPECT_EQ(read_file((out / "events.csv").string()).rfind("t,kind,link,target\n", 0), 0u);
}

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

// ---- help -----------------------------------------------------------------------------------

// The help line of `opt` reads "  --opt TYPE=DEFAULT ...", TYPE in capitals (CLI11's format).
bool shows_default(const std::string& help, const std::string& opt) {
  const size_t at = help.find("  " + opt + " ");
  if (at == std::string::npos) return false;
  const size_t b = at + opt.size() + 3;
  const size_t e = help.find_first_of(" \n", b);
  const std::string type = help.substr(b, e == std::string::npos ? std::string::npos : e - b);
  const size_t eq = type.find('=');
  return !type.empty() && std::isupper(static_cast<unsigned char>(type[0])) &&
         eq != std::string::npos && eq + 1 < type.size();
}

TEST(CliHelp, EachSubcommandListsItsOptionsWithDefaults) {
  struct Want {
    const char* command;
    std::vector<const char*> texts;
    std::vector<const char*> with_default;
  };
  const std::vector<Want> wants = {
      {"run",
       {"--out", "--duration", "--dt", "--sample-rate", "--frames", "--fps", "--width", "--height",
        "--video", "--quiet", "--camera", "--detector", "=30", "=1280", "=720", "=follow", "=fcl",
        "default: the scene's"},
       {"--fps", "--width", "--height", "--camera", "--detector"}},
      {"validate", {"scene", "Scene file (JSON)"}, {}},
      {"figures",
       {"--out", "--scene", "--open-scene", "--duration", "--width", "--height", "paper.json",
        "open_ground.json", "default: the scenes'"},
       {"--scene", "--open-scene", "--width", "--height"}},
      {"plot", {"--out", "--scene", "default: DIR/plots"}, {}},
  };
  for (const Want& w : wants) {
    SCOPED_TRACE(w.command);
    const Proc p = run({w.command, "--help"});
    EXPECT_EQ(p.code, 0) << describe(p);
    for (const char* t : w.texts) EXPECT_NE(p.out.find(t), std::string::npos) << t << "\n" << p.out;
    // Every option with a built-in default shows it ("--fps INT:POSITIVE=30").
    for (const char* opt : w.with_default) {
      EXPECT_TRUE(shows_default(p.out, opt)) << opt << " has no default\n" << p.out;
    }
  }
  const Proc top = run({"--help"});
  EXPECT_EQ(top.code, 0) << describe(top);
  for (const char* c : {"run", "validate", "figures", "plot"})
    EXPECT_NE(top.out.find(c), std::string::npos) << c << "\n" << top.out;
}

TEST(CliHelp, NoSubcommandOrUnknownSubcommandFails) {
  const Proc none = run({});
  EXPECT_NE(none.code, 0) << describe(none);
  EXPECT_FALSE(none.err.empty());
  const Proc unknown = run({"simulate", "x.json"});
  EXPECT_NE(unknown.code, 0) << describe(unknown);
  EXPECT_FALSE(unknown.err.empty()) << describe(unknown);
}

}  // namespace
