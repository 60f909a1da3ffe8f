// Issue 18, in process: the scene validator's limits (scene/scene_limits.hpp), the engine's
// checked sizes, FCL kept away from non-finite boxes, the dense fallback allocated only when
// it runs, and OutputFile's write-failure contract.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "engine/checked_size.hpp"
#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "output/output_file.hpp"
#include "scene/scene.hpp"
#include "scene/scene_limits.hpp"
#include "test_temp_dir.hpp"

namespace snake {
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + "\n";
  return s;
}

bool has_error(const io::SceneLoad& l, const std::string& text) {
  for (const std::string& e : l.errors)
    if (e.find(text) != std::string::npos) return true;
  return false;
}

io::SceneLoad parse(const std::string& text) { return io::parse_scene(text, "scene.json", "."); }

// ---- 6. coordinates --------------------------------------------------------------------------

TEST(SceneLimits, CoordinatesAreBoundedTo1e6Metres) {
  const io::SceneLoad far = parse(R"({"obstacles": [
      {"center": [1e160, 0.0], "radius": 0.2}, {"center": [2e160, 1.0], "radius": 0.2}]})");
  EXPECT_FALSE(far.ok);
  EXPECT_TRUE(has_error(far, "scene.json: obstacles[0].center: must be within +-1e+06 m"))
      << joined(far.errors);
  EXPECT_TRUE(has_error(far, "obstacles[1].center")) << joined(far.errors);
  EXPECT_FALSE(parse(R"({"snake": {"start": {"position": [2e6, 0]}}})").ok);
  EXPECT_FALSE(parse(R"({"obstacles": [{"center": [3, 0], "radius": 2e6}]})").ok);
  EXPECT_FALSE(
      parse(R"({"obstacles": [{"shape": "box", "center": [3, 0], "size": [1, 1e7, 1]}]})").ok);
  // Just inside the bound stays valid.
  const io::SceneLoad near =
      parse(R"({"obstacles": [{"center": [9.9e5, -9.9e5], "radius": 0.2}]})");
  EXPECT_TRUE(near.ok) << joined(near.errors);
}

TEST(FclDetectorLimits, NonFiniteAndHugeBoxesStayOutOfTheTree) {
  io::SceneLoad l = parse("{}");
  ASSERT_TRUE(l.ok);
  Model model = l.scene.model;
  // Built directly (the validator would refuse these): FCL's tree crashed on them.
  for (double x : {1e160, 2e160, std::numeric_limits<double>::infinity(), 1.0}) {
    Obstacle o;
    o.center = Eigen::Vector2d(x, 0.35);
    o.radius = 0.2;
    model.obstacles.push_back(o);
  }
  model.obstacles.back().center = Eigen::Vector2d(0.0, 0.0);  // one under the snake
  geometry::FclDetector det(contact_world(model));
  State s = initial_state(model, l.scene.start);
  std::vector<LinkPose> poses(static_cast<std::size_t>(model.n));
  for (int i = 0; i < model.n; ++i) poses[static_cast<std::size_t>(i)] = link_pose(s.q, i);
  std::vector<ContactPoint> out;
  det.detect(poses.data(), 0.01, out);
  ASSERT_FALSE(out.empty()) << "the finite obstacle under the snake must still be found";
  for (const ContactPoint& c : out) EXPECT_EQ(c.target, 3) << "only the finite obstacle";
  // A non-finite link pose asks FCL nothing.
  poses[0].r_G = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  out.clear();
  det.detect(poses.data(), 0.01, out);
  for (const ContactPoint& c : out) EXPECT_NE(c.link, 0);
}

// ---- 7. sizes and work ---------------------------------------------------------------------

TEST(SceneLimits, WorkLimitNamesTheLimitAndWhy) {
  // 10000 links and 72000 obstacles overflowed an int in the contact ids before.
  std::ostringstream s;
  s << R"({"snake": {"links": 10000, "start": {"position": [0, -1000]}}, "ground": {}, "obstacles": [)";
  for (int j = 0; j < 72000; ++j)
    s << (j ? "," : "") << "{\"center\": [" << j << ", 100], \"radius\": 0.1}";
  s << "]}";
  const auto t0 = std::chrono::steady_clock::now();
  const io::SceneLoad l = parse(s.str());
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(l.ok);
  EXPECT_TRUE(has_error(l,
                        "scene.json: obstacles: snake.links x obstacles = 7.2e+08, more than "
                        "the limit of 1e+07 (the engine keeps contact state for every "
                        "link-obstacle pair)"))
      << joined(l.errors);
  EXPECT_LT(secs, 20.0);
}

TEST(SceneLimits, AdmitsLongRunsAndEverySampleRateUpToOnePerStep) {
  // 1e8 steps (1e5 s at 1 ms) and sample_rate = 1/dt are valid; 1e12 + 1 steps and a rate
  // above 1/dt are not.
  const io::SceneLoad longrun =
      parse(R"({"simulation": {"duration": 1e5, "dt": 0.001, "sample_rate": 1000}})");
  EXPECT_TRUE(longrun.ok) << joined(longrun.errors);
  const io::SceneLoad fine =
      parse(R"({"simulation": {"duration": 1, "dt": 1e-7, "sample_rate": 1e7}})");
  EXPECT_TRUE(fine.ok) << joined(fine.errors);
  const io::SceneLoad fast = parse(R"({"simulation": {"sample_rate": 1e300}})");
  EXPECT_FALSE(fast.ok);
  EXPECT_TRUE(
      has_error(fast, "scene.json: simulation.sample_rate: must be <= 1 / simulation.dt = 1000 Hz"))
      << joined(fast.errors);
  const io::SceneLoad above = parse(R"({"simulation": {"dt": 0.01, "sample_rate": 100.001}})");
  EXPECT_FALSE(above.ok);
  const io::SceneLoad steps = parse(R"({"simulation": {"duration": 1e10, "dt": 0.001}})");
  EXPECT_FALSE(steps.ok);
  EXPECT_TRUE(has_error(steps, "simulation.duration: more than 1e12 steps"))
      << joined(steps.errors);
}

TEST(CheckedSize, ProductsThatOverflowThrow) {
  EXPECT_EQ(checked_size({3, 10000, 72000}), 2160000000u);
  EXPECT_THROW(checked_size({std::numeric_limits<std::size_t>::max(), 2}), std::length_error);
  EXPECT_EQ(checked_size({0, std::numeric_limits<std::size_t>::max(), 5}), 0u);
}

TEST(EngineSizes, NoStateSizedByLinkObstaclePairs) {
  // 10000 links x 72000 obstacles overflowed an int in the per-pair contact ids (2n + 3 n N);
  // contacts are now keyed (engine/contact.hpp, ContactKey), so nothing in the workspace grows
  // with links x obstacles and building it must neither throw nor wrap.
  Model model;
  model.n = 10000;
  model.obstacles.resize(72000);  // (the validator refuses this scene; the engine copes)
  for (std::size_t j = 0; j < model.obstacles.size(); ++j)
    model.obstacles[j].center = Eigen::Vector2d(static_cast<double>(j), 100.0);
  EXPECT_NO_THROW(Workspace ws(model));
}

// ---- 8. the dense fallback matrix --------------------------------------------------------------

TEST(DenseFallback, FourThousandLinksNeedNoDenseMatrixUpFront) {
  // (12 n)^2 doubles reserved up front were 18 GB here: "out of memory" with 114 MB in use.
  io::SceneLoad l = parse(R"({"snake": {"links": 4000}, "ground": {},
                             "simulation": {"duration": 0.002, "dt": 0.001}})");
  ASSERT_TRUE(l.ok) << joined(l.errors);
  const Model& model = l.scene.model;
  State s = initial_state(model, l.scene.start);
  Workspace ws(model);
  StepReport rep;
  step(model, l.scene.options.step, l.scene.options.step.dt, nullptr, s, ws, rep);
  EXPECT_TRUE(s.q.allFinite());
  EXPECT_GT(rep.active_ground, 4000);  // every link rests on the ground
  EXPECT_TRUE(rep.converged);
  EXPECT_LE(ws.scratch.delassus.dense_G().rows(), ChainDelassus::kMaxDenseRows);
}

TEST(DenseFallback, BeyondTheDenseLimitTheFallbackIsSkippedAndTheStepSaysUnconverged) {
  // 4000 resting links give > 8000 contact rows, twice ChainDelassus::kMaxDenseRows. With no
  // Newton iterations the fallback is asked for: it must not build a 0.5 GB G, and the step
  // must come back at once, finite and honestly unconverged.
  io::SceneLoad l = parse(R"({"snake": {"links": 4000}, "ground": {},
                             "simulation": {"duration": 0.002, "dt": 0.001}})");
  ASSERT_TRUE(l.ok) << joined(l.errors);
  const Model& model = l.scene.model;
  StepOptions opt = l.scene.options.step;
  opt.max_iterations = 0;
  State s = initial_state(model, l.scene.start);
  Workspace ws(model);
  StepReport rep;
  step(model, opt, opt.dt, nullptr, s, ws, rep);
  EXPECT_GT(2 * rep.active_ground, ChainDelassus::kMaxDenseRows);
  EXPECT_TRUE(rep.used_fallback);
  EXPECT_FALSE(rep.converged);
  EXPECT_GT(rep.residual, opt.tolerance);
  EXPECT_LE(rep.iterations, 1);  // no Gauss-Seidel sweep ran
  EXPECT_TRUE(s.q.allFinite());
  EXPECT_EQ(ws.scratch.delassus.dense_G().rows(), 0);  // nothing was allocated for it
}

// ---- 9. file sizes ---------------------------------------------------------------------------

TEST(SceneLimits, SceneFilesAndMeshesHaveASizeLimit) {
  test::TempDir dir("snakesim_limits_");
  const auto big = dir.path / "big.json";
  { std::ofstream(big) << "{}"; }
  std::filesystem::resize_file(big, (64u << 20) + 1);  // sparse: nothing is read
  io::SceneLoad l = io::load_scene(big.string());
  EXPECT_FALSE(l.ok);
  ASSERT_EQ(l.errors.size(), 1u) << joined(l.errors);
  EXPECT_NE(l.errors[0].find("larger than the limit of 64 MB for scene files"), std::string::npos)
      << l.errors[0];
  // Not a regular file: refused before it is opened (issue 26; it was read up to the limit).
  const auto t0 = std::chrono::steady_clock::now();
  l = io::load_scene("/dev/zero");
  EXPECT_FALSE(l.ok);
  ASSERT_EQ(l.errors.size(), 1u);
  EXPECT_EQ(l.errors[0], "/dev/zero: not a regular file (a character device)");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);

  const auto mesh = dir.path / "huge.stl";
  { std::ofstream(mesh) << "solid x\nendsolid x\n"; }
  std::filesystem::resize_file(mesh, (64u << 20) + 1);
  l = parse(R"({"obstacles": [{"shape": "mesh", "center": [3, 0], "file": ")" + mesh.string() +
            R"("}]})");
  EXPECT_FALSE(l.ok);
  EXPECT_TRUE(has_error(l, "larger than the limit of 64 MB for meshes")) << joined(l.errors);
}

// ---- 10. iteration bounds ----------------------------------------------------------------------

TEST(SceneLimits, FallbackIterationsBoundedToleranceNot) {
  const io::SceneLoad many =
      parse(R"({"solver": {"max_fallback_iterations": 2147483647, "tolerance": 1e-300}})");
  EXPECT_FALSE(many.ok);
  EXPECT_TRUE(has_error(many, "scene.json: solver.max_fallback_iterations: must be <= 100000"))
      << joined(many.errors);
  const io::SceneLoad ok =
      parse(R"({"solver": {"max_fallback_iterations": 0, "tolerance": 1e-18}})");
  EXPECT_TRUE(ok.ok) << joined(ok.errors);
  EXPECT_TRUE(parse(R"({"solver": {"max_fallback_iterations": 100000}})").ok);
}

TEST(SolverStop, AStopFlagEndsALongFallbackAtOnce) {
  // Unreachable tolerance: Newton and then 1e5 Gauss-Seidel sweeps in every step.
  io::SceneLoad l = parse(R"({"snake": {"links": 11}, "ground": {},
                             "solver": {"max_fallback_iterations": 100000, "tolerance": 1e-300}})");
  ASSERT_TRUE(l.ok) << joined(l.errors);
  const Model& model = l.scene.model;
  State s = initial_state(model, l.scene.start);
  Workspace ws(model);
  std::atomic<bool> stop{true};  // already set: the step must return without the sweeps
  ws.scratch.solver.set_stop_flag(&stop);
  StepReport rep;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 5; ++k)
    step(model, l.scene.options.step, l.scene.options.step.dt, nullptr, s, ws, rep);
  const double stopped =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(s.q.allFinite());
  stop = false;
  const auto t1 = std::chrono::steady_clock::now();
  step(model, l.scene.options.step, l.scene.options.step.dt, nullptr, s, ws, rep);
  const double full = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  EXPECT_FALSE(rep.converged);
  EXPECT_TRUE(rep.used_fallback);
  EXPECT_GT(rep.iterations, 1000) << "the sweeps ran without the flag";
  EXPECT_LT(stopped, 0.2 * full) << "5 stopped steps " << stopped << " s, one full step " << full
                                 << " s";
}

// ---- 3. OutputFile ---------------------------------------------------------------------------

// Runs `f` in a child process under a file size limit of `bytes`; returns its exit code.
template <class F>
int with_file_size_limit(std::size_t bytes, F f) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit rl{static_cast<rlim_t>(bytes), static_cast<rlim_t>(bytes)};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    ::_exit(f());
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

TEST(OutputFile, WriteFailureKeepsCompleteRecordsAndSaysWhy) {
  test::TempDir dir("snakesim_outfile_");
  const std::string path = (dir.path / "rows.csv").string();
  const int rc = with_file_size_limit(100000, [&] {
    io::OutputFile f;
    std::string err;
    std::atomic<bool> flag{false};
    f.set_failure_flag(&flag);
    if (!f.open(path, err)) return 10;
    std::string row(99, 'x');
    row += '\n';  // 100-byte records; the limit falls inside the 1001st
    int written = 0;
    for (int k = 0; k < 5000 && f.write(row); ++k) ++written;
    if (!f.failed() || !flag.load()) return 11;
    if (f.error_number() != EFBIG) return 12;
    if (f.error().find(path + ": write failed: ") != 0) return 13;
    if (f.write(row)) return 14;   // stays failed
    if (f.commit(err)) return 15;  // false, but the complete rows are under the final name
    if (err.find("errno 27") == std::string::npos) return 16;
    return 0;
  });
  ASSERT_EQ(rc, 0);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_EQ(text.size(), 100000u);
  EXPECT_EQ(text.size() % 100, 0u);
  EXPECT_EQ(text.back(), '\n');
  for (const auto& e : std::filesystem::directory_iterator(dir.path))
    EXPECT_EQ(e.path().filename().string(), "rows.csv") << "a temporary was left";
}

// Issue 26, item 11: a whole-file rewrite that fails (full disk, file size limit) keeps the
// older file under the final name; it was cut to its complete records (none) and renamed.
TEST(OutputFile, FailedRewriteKeepsTheOldFile) {
  test::TempDir dir("snakesim_outfile_");
  const std::string path = dir.write("sweep.json", "{\"old\": \"and good\"}\n");
  const std::string summary = dir.write("summary.json", "{\"summary\": 1}\n");
  const int rc = with_file_size_limit(10, [&] {
    std::string err;
    if (io::write_file_atomic(path, std::string(100, 'x'), err)) return 10;
    if (err.find("errno 27") == std::string::npos) return 11;
    if (err.find("not replaced") == std::string::npos) return 12;
    io::OutputFile f;  // a reserved file committed whole (summary.json)
    if (!f.open(summary, err)) return 13;
    f.write(std::string(100, 'y'));
    if (f.commit_whole(err)) return 14;
    return 0;
  });
  ASSERT_EQ(rc, 0);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "{\"old\": \"and good\"}\n");
  std::ifstream in2(summary, std::ios::binary);
  std::stringstream ss2;
  ss2 << in2.rdbuf();
  EXPECT_EQ(ss2.str(), "{\"summary\": 1}\n");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) {
    ++files;
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 2);
}

TEST(OutputFile, UniqueExclusiveTemporariesAndNoSymlinkFollowed) {
  test::TempDir dir("snakesim_outfile_");
  const std::string path = (dir.path / "a.csv").string();
  const std::string victim = (dir.path / "victim").string();
  std::ofstream(victim) << "keep";
  std::filesystem::create_symlink(victim, path + ".tmp");
  std::filesystem::create_symlink(victim, path);
  io::OutputFile f1, f2;
  std::string err;
  ASSERT_TRUE(f1.open(path, err)) << err;
  ASSERT_TRUE(f2.open(path, err)) << err;
  EXPECT_NE(f1.temp_path(), f2.temp_path());
  EXPECT_NE(f1.temp_path().find(".tmp-" + std::to_string(::getpid()) + "-"), std::string::npos);
  f1.write("one\n");
  f2.write("two\n");
  ASSERT_TRUE(f1.commit(err)) << err;
  EXPECT_TRUE(std::filesystem::is_regular_file(std::filesystem::symlink_status(path)));
  std::ifstream v(victim);
  std::string s;
  v >> s;
  EXPECT_EQ(s, "keep");
  f2.discard();
  EXPECT_FALSE(std::filesystem::exists(f2.temp_path()));
}

TEST(FolderLock, SecondLockOnTheSameFolderFails) {
  test::TempDir dir("snakesim_lock_");
  const std::string out = (dir.path / "out").string();
  std::string err;
  {
    io::FolderLock a;
    ASSERT_TRUE(a.acquire(out, err)) << err;
    // flock locks belong to the open file description: a second open in this process conflicts
    // like another process would.
    io::FolderLock b;
    EXPECT_FALSE(b.acquire(out, err));
    EXPECT_NE(err.find("another snakesim is writing into this output folder"), std::string::npos)
        << err;
  }
  io::FolderLock c;
  EXPECT_TRUE(c.acquire(out, err)) << err;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(out), {}), 0) << "no lock file left";
}

}  // namespace
}  // namespace snake
