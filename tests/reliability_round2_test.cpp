// Issue 26 ("Nothing lost, nothing hung, second round") and the sweep items of issue 25, in
// process: the contact limit of one link, out of memory in a step, input files that are not
// regular or too large or too deep, sweeps on any valid scene, resumes keyed on content and
// rows that must read back as their case. (End to end: tests/cli_reliability_*_test.cpp.)
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include "base/input_file.hpp"
#include "base/json_text.hpp"
#include "engine/ground.hpp"
#include "engine/stepper.hpp"
#include "scene/gait_table.hpp"
#include "scene/mesh.hpp"
#include "scene/scene.hpp"
#include "scene/scene_limits.hpp"
#include "scene/scene_override.hpp"
#include "sim/driver.hpp"
#include "sweep/sweep_results.hpp"
#include "sweep/sweep_spec.hpp"
#include "tests/support/scenes.hpp"
#include "tests/test_temp_dir.hpp"

namespace snake {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kPaper = std::string(SNAKESIM_ASSETS) + "/scenes/paper.json";

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

// ---- item 1: the contact limit of one link ---------------------------------------------

// `count` contacts on link 0 (copies of its front ground contact, each its own element of
// obstacle 0), the rest of the links none.
class CrowdedDetector : public ObstacleDetector {
 public:
  CrowdedDetector(const Model& m, int count) : model_(m), count_(count) {}
  void detect(const LinkPose* poses, double, double, std::vector<ContactPoint>& out) override {
    for (int k = 0; k < count_; ++k) {
      ContactPoint cp = ground_contact(model_, poses[0], 0, true);
      cp.target = 0;
      cp.element = k;
      cp.g = 0.0;
      out.push_back(cp);
    }
  }
  void detect_pair(const LinkPose&, int, int, double, std::vector<ContactPoint>&) override {}

 private:
  const Model& model_;
  int count_;
};

TEST(ContactLimit, ALinkBeyondTheLimitStopsTheRunAtOnceWithItsReason) {
  Model m = scenes::straight_snake();
  m.has_ground = false;                                      // only the detector's contacts count
  m.obstacles.push_back(scenes::cylinder(50.0, 50.0, 0.1));  // so the detector is asked
  Options opt;
  opt.run.duration = 1.0;
  opt.step.dt = 1e-3;
  // At the limit the run goes on; one more and the first step stops (the local solve of
  // 15,500 contacts segfaulted on an int overflow, 5,000 took 5.3 GB a step).
  for (const int count : {kMaxContactsPerLink, kMaxContactsPerLink + 1, 20000}) {
    CrowdedDetector det(m, count);
    State s = initial_state(m, StartParams{});
    const State s0 = s;
    Options o = opt;
    o.run.duration = count == kMaxContactsPerLink ? 2e-3 : 1.0;
    const auto t0 = Clock::now();
    const RunResult r = run(m, o, s, &det, {});
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    if (count == kMaxContactsPerLink) {
      EXPECT_NE(r.reason, StopReason::ContactLimit) << r.message;
      continue;
    }
    EXPECT_EQ(r.reason, StopReason::ContactLimit) << count;
    EXPECT_STREQ(stop_reason_name(r.reason), "contact_limit");
    EXPECT_EQ(r.steps, 0);
    EXPECT_EQ(r.t_end, 0.0);
    EXPECT_NE(r.message.find("link 1 has " + std::to_string(count) + " contacts"),
              std::string::npos)
        << r.message;
    EXPECT_NE(r.message.find("limit of " + std::to_string(kMaxContactsPerLink)), std::string::npos)
        << r.message;
    EXPECT_EQ(s.q, s0.q);  // the state is the last whole step's
    EXPECT_LT(secs, 5.0);
  }
}

// ---- item 13: out of memory in a step ends the run like any other stop ------------------

class ThrowsAtStep : public RunObserver {
 public:
  explicit ThrowsAtStep(long at) : at_(at) {}
  void on_step(const Model&, const State&, const StepReport&) override {
    if (++steps_ == at_) throw std::bad_alloc();
  }
  void on_finish(const Model&, const State&, const RunResult& r) override {
    finished = true;
    reason = r.reason;
  }
  bool finished = false;
  StopReason reason = StopReason::Completed;

 private:
  long at_, steps_ = 0;
};

TEST(OutOfMemory, BadAllocInAStepStopsTheRunAndTheObserversFinish) {
  const Model m = scenes::straight_snake();
  Options opt;
  opt.run.duration = 1.0;
  State s = initial_state(m, StartParams{});
  ThrowsAtStep obs(20);
  const RunResult r = run(m, opt, s, nullptr, {&obs});
  EXPECT_EQ(r.reason, StopReason::OutOfMemory);
  EXPECT_STREQ(stop_reason_name(r.reason), "out_of_memory");
  EXPECT_EQ(r.steps, 20);  // the 20th step was whole when its observer ran out of memory
  EXPECT_NEAR(r.t_end, 20 * opt.step.dt, 1e-12);
  EXPECT_NE(r.message.find("out of memory"), std::string::npos);
  EXPECT_TRUE(obs.finished);  // writers commit their rows in on_finish / their destructor
  EXPECT_EQ(obs.reason, StopReason::OutOfMemory);
}

// Out of memory in the last sample (which finish() emits) or in an on_finish: the run ends as
// out of memory and every observer still finishes (a writer commits its rows there; thrown
// through finish(), its uncommitted file would have been removed).
class ThrowsAtSample : public RunObserver {
 public:
  ThrowsAtSample(int at_sample, bool at_finish) : at_(at_sample), at_finish_(at_finish) {}
  double sample_rate() const override { return 100.0; }
  void on_sample(const Model&, const State&, const std::vector<ContactForce>&) override {
    if (++samples == at_) throw std::bad_alloc();
  }
  void on_finish(const Model&, const State&, const RunResult& r) override {
    ++finishes;
    reason = r.reason;
    if (at_finish_) throw std::bad_alloc();
  }
  int samples = 0, finishes = 0;
  StopReason reason = StopReason::Completed;

 private:
  int at_;
  bool at_finish_;
};

TEST(OutOfMemory, BadAllocInTheLastSampleOrAFinishStillFinishesEveryObserver) {
  const Model m = scenes::straight_snake();
  Options opt;
  opt.run.duration = 0.1;  // samples at t = 0, 0.01, ..., 0.1: the 11th is finish()'s
  struct Case {
    int at_sample;
    bool at_finish;
  };
  for (const Case c : {Case{11, false}, Case{0, true}}) {
    State s = initial_state(m, StartParams{});
    ThrowsAtSample first(c.at_sample, c.at_finish);
    ThrowsAtSample second(0, false);  // after it: must still be finished
    const RunResult r = run(m, opt, s, nullptr, {&first, &second});
    EXPECT_EQ(r.reason, StopReason::OutOfMemory) << c.at_sample;
    EXPECT_NE(r.message.find("out of memory"), std::string::npos) << r.message;
    EXPECT_EQ(r.steps, 100);  // every step was taken
    EXPECT_EQ(first.finishes, 1);
    EXPECT_EQ(second.finishes, 1);
    EXPECT_EQ(second.samples, 11);
    // An on_finish after the failure sees it.
    EXPECT_EQ(second.reason, StopReason::OutOfMemory) << c.at_sample;
  }
}

// ---- items 4, 8, 19: what is read as an input file ---------------------------------------

TEST(InputFile, FifosDevicesDirectoriesAndHugeFilesAreRefusedUnread) {
  test::TempDir d("snakesim_input_");
  const std::string fifo = (d.path / "scene.json").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string text, err;
  const auto t0 = Clock::now();
  EXPECT_FALSE(io::read_scene_file(fifo, text, err));  // blocked in open() forever before
  EXPECT_EQ(err, "not a regular file (a FIFO)");
  EXPECT_FALSE(io::read_scene_file("/dev/zero", text, err));
  EXPECT_EQ(err, "not a regular file (a character device)");
  EXPECT_FALSE(io::read_scene_file(d.path.string(), text, err));
  EXPECT_EQ(err, "not a regular file (a directory)");
  const std::string sparse = (d.path / "huge.json").string();
  { std::ofstream(sparse) << "{}"; }
  fs::resize_file(sparse, std::uintmax_t{8} << 30);  // sparse: nothing is written
  EXPECT_FALSE(io::read_scene_file(sparse, text, err));
  EXPECT_EQ(err.find("file is larger than the limit of 64 MB for scene files (8589934592 bytes)"),
            0u)
      << err;
  const std::string link = (d.path / "link.json").string();
  fs::create_symlink(sparse, link);
  EXPECT_FALSE(io::read_input_file(link, {1 << 20, "x", false}, text, err));
  EXPECT_EQ(err, "not a regular file (a symlink)");
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 2.0);
  const io::SceneLoad l = io::load_scene(fifo);
  ASSERT_FALSE(l.ok);
  EXPECT_EQ(l.errors[0], fifo + ": not a regular file (a FIFO)");
}

// ---- sweeps -----------------------------------------------------------------------------

struct SweepDir : test::TempDir {
  SweepDir() : test::TempDir("snakesim_sweep2_") {}
  io::SweepPlan load(const std::string& sweep_text, std::vector<std::string>& errors,
                     const std::vector<io::SceneOverride>& set = {}) const {
    io::SweepPlan p;
    errors.clear();
    io::load_sweep(write("s.json", sweep_text), set, p, errors);
    return p;
  }
};

TEST(SweepSpec, DeepAndHugeSweepFilesAreRefusedNotCrashed) {
  SweepDir d;
  std::vector<std::string> errors;
  // 100,000 levels: a recursive copy overflowed the stack.
  std::string deep = R"({"scene": ")" + kPaper + R"(", "axes": {"gait.amplitude_deg": )";
  deep += std::string(100000, '[') + "1" + std::string(100000, ']') + "}}";
  d.load(deep, errors);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors[0].find("s.json: nested more than 512 levels deep"), std::string::npos)
      << errors[0];
  // A sweep file that names a FIFO or /dev/zero as its scene, or an 8 GB sweep file.
  ::mkfifo((d.path / "fifo.json").c_str(), 0600);
  d.load(R"({"scene": "fifo.json"})", errors);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(joined(errors).find("fifo.json: not a regular file (a FIFO)"), std::string::npos)
      << joined(errors);
  d.load(R"({"scene": "/dev/zero"})", errors);
  EXPECT_NE(joined(errors).find("/dev/zero: not a regular file"), std::string::npos);
  const std::string big = d.write("big.json", "{}");
  fs::resize_file(big, std::uintmax_t{8} << 30);
  io::SweepPlan p;
  errors.clear();
  EXPECT_FALSE(io::load_sweep(big, {}, p, errors));
  EXPECT_NE(joined(errors).find("larger than the limit of 64 MB for sweep files"),
            std::string::npos)
      << joined(errors);
  // A 100 MB scene is refused here as `validate` refuses it.
  const std::string scene = d.write("scene100.json", "{}");
  fs::resize_file(scene, std::uintmax_t{100} << 20);
  d.load(R"({"scene": "scene100.json"})", errors);
  EXPECT_NE(joined(errors).find("larger than the limit of 64 MB for scene files"),
            std::string::npos)
      << joined(errors);
}

TEST(SweepSpec, CasesTimesRepeatsHasALimit) {
  SweepDir d;
  std::vector<std::string> errors;
  d.load(R"({"scene": ")" + kPaper +
             R"(", "axes": {"gait.amplitude_deg": {"from": 1, "to": 2, "steps": 1000}},
             "repeats": 10000})",
         errors);
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_NE(errors[0].find("1000 cases x 10000 repeats = 10000000 runs, more than the limit of "
                           "1000000"),
            std::string::npos)
      << errors[0];
}

TEST(SweepSpec, PerturbedRepeatsWorkOnASceneWithoutAStart) {
  SweepDir d;
  // Only the required keys: no snake.start (the perturbation inserted a null there, and every
  // perturbed repeat was invalid with "snake.start: must be an object").
  const std::string scene = d.write("minimal.json", R"({"gait": {"type": "none"}})");
  ASSERT_TRUE(io::load_scene(scene).ok) << joined(io::load_scene(scene).errors);
  std::vector<std::string> errors;
  const io::SweepPlan p = d.load(
      R"({"scene": "minimal.json", "repeats": 3, "perturb": {"position_m": 0.01, "heading_deg": 2}})",
      errors);
  ASSERT_TRUE(errors.empty()) << joined(errors);
  const io::SceneLoad r0 = io::case_scene(p, 0, 0);
  ASSERT_TRUE(r0.ok) << joined(r0.errors);
  for (int r = 1; r < 3; ++r) {
    const io::SceneLoad l = io::case_scene(p, 0, r);
    ASSERT_TRUE(l.ok) << joined(l.errors);
    double dx = 0, dy = 0, dh = 0;
    io::perturbation(p, r, dx, dy, dh);
    EXPECT_NE(dx, 0.0);
    EXPECT_NEAR(l.scene.start.position.x() - r0.scene.start.position.x(), dx, 1e-15);
    EXPECT_NEAR(l.scene.start.position.y() - r0.scene.start.position.y(), dy, 1e-15);
  }
}

TEST(SweepSpec, TheResolvedSweepKeysOnTheScenesContentAndSaysWhatChanged) {
  SweepDir d;
  d.write("scene.json", R"({"gait": {"type": "none"}, "ground": {"friction": 0.1}})");
  const std::string sw = R"({"scene": "scene.json", "axes": {"ground.friction": [0.1, 0.2]}})";
  std::vector<std::string> errors;
  const io::SweepPlan a = d.load(sw, errors);
  ASSERT_TRUE(errors.empty()) << joined(errors);
  EXPECT_EQ(a.resolved_json, d.load(sw, errors).resolved_json);  // same content, same plan
  d.write("scene.json", R"({"gait": {"type": "none"}, "ground": {"friction": 0.3}})");
  const io::SweepPlan b = d.load(sw, errors);
  ASSERT_TRUE(errors.empty()) << joined(errors);
  EXPECT_NE(a.resolved_json, b.resolved_json);  // the path alone was the key before
  EXPECT_NE(io::sweep_difference(a.resolved_json, b.resolved_json)
                .find("the scene file's content changed since"),
            std::string::npos);
  const io::SweepPlan c = d.load(sw, errors, {{"simulation.duration", "1"}});
  EXPECT_EQ(io::sweep_difference(b.resolved_json, c.resolved_json), "set differs");
  EXPECT_EQ(io::sweep_difference("garbage", c.resolved_json),
            "its sweep.json is not one that snakesim sweep wrote");
}

// Item 18: a resumed row must be one this plan writes for its case, byte for byte.
TEST(SweepResults, HandEditedRowsAreRunAgain) {
  SweepDir d;
  std::vector<std::string> errors;
  const io::SweepPlan p =
      d.load(R"({"scene": ")" + kPaper +
                 R"(", "axes": {"description": ["a", "two\nlines"]}, "repeats": 1})",
             errors);
  ASSERT_TRUE(errors.empty()) << joined(errors);
  io::CaseOutcome o;
  o.x_cg_end = 1.5;
  o.distance = 1.5;
  o.steps = 10;
  const std::string good0 = io::result_row(p, 0, 0, io::outcome_cells(o));
  const std::string good1 = io::result_row(p, 1, 0, io::outcome_cells(o));
  EXPECT_EQ(good1.find('\n'), std::string::npos) << good1;  // one line: it can be read back
  const std::string head = io::results_header(p) + "\n";
  auto kept = [&](const std::string& row) {
    return io::read_complete_rows(p, head + row + "\n", "").size();
  };
  EXPECT_EQ(kept(good0), 1u);
  EXPECT_EQ(kept(good1), 1u);  // an axis value with a newline was never recognised as done
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string r = good0;
    const size_t at = r.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return r.replace(at, from.size(), to);
  };
  EXPECT_EQ(kept(edited(",1.5,0,1.5,", ",1e400,0,1.5,")), 0u);
  EXPECT_EQ(kept(edited(",1.5,0,1.5,", ",garbage,0,1.5,")), 0u);
  EXPECT_EQ(kept(edited("ok,completed", "failed,completed")), 0u);
  EXPECT_EQ(kept(edited("ok,completed", "ok,non_finite_state")), 0u);
  EXPECT_EQ(kept(edited(",10,", ",ten,")), 0u);
  io::CaseOutcome f = io::outcome_of(RunResult{});
  f.status = "failed";
  f.stop_reason = "contact_limit";
  f.message = "link 1 has 300 contacts, \"quoted\"\nand a newline";
  EXPECT_EQ(kept(io::result_row(p, 0, 0, io::outcome_cells(f))), 1u);
}

// ---- items 2 and 17: non-UTF-8 text and keys the override made -----------------------------

TEST(JsonText, InvalidUtf8IsReplacedNotThrown) {
  const nlohmann::json j = {{"path", std::string("/tmp/caf\xe9/out")}};
  EXPECT_THROW((void)j.dump(), nlohmann::json::type_error);
  const std::string t = io::json_text(j, 2);
  EXPECT_NE(t.find("caf\xef\xbf\xbd/out"), std::string::npos) << t;  // U+FFFD
  EXPECT_FALSE(nlohmann::json::parse(t, nullptr, false).is_discarded());
}

TEST(SceneOverride, AnUnknownNestedKeyIsBlamedOnTheSetNotTheScene) {
  std::vector<io::SceneOverride> set(1);
  std::string e;
  ASSERT_TRUE(io::parse_override("snake.foo.bar=1", set[0], e)) << e;
  const io::SceneLoad r = io::load_scene(kPaper, set);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.errors[0], "--set snake.foo.bar: unknown field") << joined(r.errors);
}

// ---- items 5 and 19: terrain within the limits, table files with a size ------------------

bool has_error(const io::SceneLoad& r, const std::string& text) {
  for (const std::string& e : r.errors)
    if (e.find(text) != std::string::npos) return true;
  return false;
}

TEST(SceneLimits, TerrainCoordinatesAreBoundedTo1e6MetresNamingTheKey) {
  test::TempDir d("snakesim_terrain2_");
  d.write("h.csv", "0,0\n0,0\n");
  d.write("tall.csv", "0,1e300\n0,0\n");
  const std::string scene = d.write("s.json", R"({"terrain": [
      {"type": "heightfield", "file": "h.csv", "origin": [1e300, 0]},
      {"type": "heightfield", "file": "h.csv", "cell": 1e300},
      {"type": "heightfield", "file": "tall.csv"},
      {"type": "box", "center": [2e6, 0], "size": [1, 1, 0.1]}]})");
  const io::SceneLoad r = io::load_scene(scene);
  ASSERT_FALSE(r.ok);
  EXPECT_TRUE(has_error(r, "s.json: terrain[0].origin: must be within +-1e+06 m"))
      << joined(r.errors);
  EXPECT_TRUE(has_error(r, "s.json: terrain[1].cell: the heightfield must be within +-1e+06 m"))
      << joined(r.errors);
  EXPECT_TRUE(has_error(r, "s.json: terrain[2].file: heights must be within +-1e+06 m"))
      << joined(r.errors);
  EXPECT_TRUE(has_error(r, "s.json: terrain[3].center: the piece must be within +-1e+06 m"))
      << joined(r.errors);
  EXPECT_EQ(r.errors.size(), 4u) << joined(r.errors);
}

TEST(SceneLimits, HeightfieldsBeyondTwoMillionTrianglesAreRefused) {
  test::TempDir d("snakesim_terrain2_");
  // 1001 x 1001 samples: 2,000,000 triangles pass, one more column is refused (a 3160 x 3160
  // field, 2e7 triangles, was valid and ran out of memory in FCL's BVH build).
  std::string row;
  for (int c = 0; c < 1001; ++c) row += c ? ",0" : "0";
  std::string big;
  for (int r = 0; r < 1001; ++r) big += row + ",0\n";
  d.write("big.csv", big);
  const io::SceneLoad r = io::load_scene(d.write(
      "s.json", R"({"ground": null, "terrain": [{"type": "heightfield", "file": "big.csv"}]})"));
  EXPECT_TRUE(has_error(r, "terrain[0].file: heightfield too large (more than 2000000 triangles)"))
      << joined(r.errors);
  // A heightfield or gait table file that is not a regular file, or too large, is not read.
  ::mkfifo((d.path / "fifo.csv").c_str(), 0600);
  const io::SceneLoad f = io::load_scene(
      d.write("f.json", R"({"terrain": [{"type": "heightfield", "file": "fifo.csv"}]})"));
  EXPECT_TRUE(has_error(f, "terrain[0].file: Unable to open file \"fifo.csv\""))
      << joined(f.errors);
  const std::string huge = d.write("huge.csv", "0,0\n");
  fs::resize_file(huge, std::uintmax_t{8} << 30);
  const auto t0 = Clock::now();
  GaitParams g;
  std::string err;
  EXPECT_FALSE(io::load_gait_table(huge, "huge.csv", 1, g, err));
  EXPECT_NE(err.find("larger than the limit of 64 MB for gait tables"), std::string::npos) << err;
  const io::SceneLoad h = io::load_scene(
      d.write("h.json", R"({"terrain": [{"type": "heightfield", "file": "huge.csv"}]})"));
  EXPECT_TRUE(has_error(h, "larger than the limit of 64 MB for heightfield files"))
      << joined(h.errors);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 2.0);  // 16 s before
}

TEST(GaitTable, SubnormalNumbersAreNumbers) {
  test::TempDir d("snakesim_gait2_");
  const std::string t = d.write("g.csv", "t,alpha_h_1,alpha_v_1\n0,1e-320,0\n1,0,-4.9e-324\n");
  GaitParams g;
  std::string err;
  ASSERT_TRUE(io::load_gait_table(t, "g.csv", 1, g, err)) << err;  // "not a finite number"
  const std::string inf = d.write("i.csv", "t,alpha_h_1,alpha_v_1\n0,1e400,0\n");
  EXPECT_FALSE(io::load_gait_table(inf, "i.csv", 1, g, err));
  EXPECT_NE(err.find("not a finite number"), std::string::npos) << err;
}

// Item 13: a degenerate mesh obstacle is bad input (validate, exit 2), not a run that stops
// in the detector's setup without a summary.
TEST(SceneChecks, DegenerateMeshObstaclesAreRefusedByTheValidator) {
  test::TempDir d("snakesim_mesh2_");
  d.write("three.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  d.write("line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n");
  for (const char* m : {"three.obj", "line.obj"}) {
    const io::SceneLoad r = io::load_scene(
        d.write("s.json", std::string(R"({"obstacles": [{"shape": "mesh", "file": ")") + m +
                              R"(", "center": [3, 0]}]})"));
    ASSERT_FALSE(r.ok) << m;
    EXPECT_TRUE(has_error(r, std::string("s.json: obstacles[0].file: \"") + m + "\": "))
        << joined(r.errors);
  }
  d.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  EXPECT_TRUE(io::load_scene(d.write("f.json", R"({"obstacles": [{"shape": "mesh", "file":
      "flat.obj", "center": [3, 0]}]})"))
                  .ok);  // flat but with area: it runs
}

// Item 10: an OBJ of 100,000 one-triangle groups (each its own object, group and material)
// loads in linear time (200,000 took 170 s before, 80,000 12.6 s: assimp looked every group
// up by name); the groups' triangles are all kept.
TEST(MeshLoading, ManySeparateObjectsLoadInLinearTime) {
  test::TempDir d("snakesim_mesh2_");
  const int groups = 100000;
  std::string obj;
  obj.reserve(static_cast<std::size_t>(groups) * 64);
  char buf[160];
  for (int k = 0; k < groups; ++k) {
    const double x = 0.01 * k;
    std::snprintf(
        buf, sizeof buf,
        "o g%d\ng grp%d\nusemtl m%d\nv %.4f 0 0\nv %.4f 0 0\nv %.4f 0.005 0\nf %d %d %d\n", k, k, k,
        x, x + 0.005, x, 3 * k + 1, 3 * k + 2, 3 * k + 3);
    obj += buf;
  }
  const std::string path = d.write("groups.obj", obj);
  io::TriMesh mesh;
  std::string err;
  const auto t0 = Clock::now();
  ASSERT_TRUE(io::load_mesh(path, 1.0, mesh, err)) << err;
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(mesh.triangles.size(), static_cast<std::size_t>(groups));
  EXPECT_NEAR(mesh.vertices.back().x(), 0.01 * (groups - 1), 1e-3);  // assimp keeps floats
  EXPECT_LT(secs, 15.0);  // far above linear (~1 s, 3 s on a loaded machine), below quadratic
}

}  // namespace
}  // namespace snake
