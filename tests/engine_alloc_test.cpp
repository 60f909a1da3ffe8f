// No heap allocation inside a time step. Every way a step could allocate is counted, switched
// on only around the steps under test (the counters count, they never fail, so the rest of the
// suite is unaffected):
//   * malloc, calloc, realloc and memalign themselves (Eigen's dynamic matrices allocate with
//     std::malloc, aligned by hand when AVX needs more than malloc's 16 bytes), interposed on
//     glibc's __libc_* functions;
//   * the global operator new and delete, plain and nothrow, and the align_val_t overloads
//     (over-aligned types such as Eigen's fixed-size AVX blocks in std::vector);
//   * Eigen's own check: the engine is built with EIGEN_RUNTIME_NO_MALLOC only if the build
//     defines it, so Eigen::internal::set_is_malloc_allowed(false) around the steps is used when
//     available (it asserts on an Eigen allocation in builds without NDEBUG).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/ledger.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "output/joint_writer.hpp"
#include "output/ledger_writers.hpp"
#include "output/run_writers.hpp"
#include "scene/scene.hpp"
#include "sim/driver.hpp"
#include "test_temp_dir.hpp"

// AddressSanitizer brings its own allocator (malloc and operator new in all their forms, which a
// replacement here would fight): under it the counters are not installed and the test skips.
#if defined(__SANITIZE_ADDRESS__)
#define SNAKESIM_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SNAKESIM_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef SNAKESIM_COUNT_ALLOCATIONS
#define SNAKESIM_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};  // operator new, all forms
std::atomic<long> g_mallocs{0};      // malloc, calloc, realloc, memalign, aligned_alloc
void* volatile g_sink = nullptr;     // keeps the compiler from eliding a test allocation
inline void count(std::atomic<long>& c) {
  if (g_counting.load(std::memory_order_relaxed)) c.fetch_add(1);
}
}  // namespace

#if SNAKESIM_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) noexcept {
  count(g_mallocs);
  return __libc_malloc(n);
}
void* calloc(std::size_t k, std::size_t n) noexcept {
  count(g_mallocs);
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  count(g_mallocs);
  return __libc_realloc(p, n);
}
void* memalign(std::size_t a, std::size_t n) noexcept {
  count(g_mallocs);
  return __libc_memalign(a, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) noexcept {
  count(g_mallocs);
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) noexcept {
  count(g_mallocs);
  void* p = __libc_memalign(a, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void free(void* p) noexcept { __libc_free(p); }
}

// GCC sees free() on what it takes for operator new's pointer; both come from malloc here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  count(g_allocations);
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  count(g_allocations);
  return __libc_malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t a) {
  count(g_allocations);
  if (void* p = __libc_memalign(static_cast<std::size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  count(g_allocations);
  return __libc_memalign(static_cast<std::size_t>(a), n ? n : 1);
}
void* operator new[](std::size_t n) {
  count(g_allocations);
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  count(g_allocations);
  if (void* p = __libc_memalign(static_cast<std::size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
#endif

namespace {
void allow_eigen_malloc(bool allowed) {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(allowed);
#else
  (void)allowed;
#endif
}
}  // namespace

namespace snake {
namespace {

// Counts the allocations of `steps` more steps; expects none.
void expect_steps_allocate_nothing(const Model& model, const StepOptions& opt,
                                   ObstacleDetector& det, State& s, Workspace& ws, StepReport& rep,
                                   int steps) {
  g_allocations = 0;
  g_mallocs = 0;
  allow_eigen_malloc(false);
  g_counting = true;
  for (int k = 0; k < steps; ++k) step(model, opt, opt.dt, &det, s, ws, rep);
  g_counting = false;
  allow_eigen_malloc(true);
  EXPECT_EQ(g_allocations.load(), 0) << "operator new calls in " << steps << " steps";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc calls in " << steps << " steps";
}

TEST(NoAllocation, PaperSceneStepsAllocateNothing) {
  if (!SNAKESIM_COUNT_ALLOCATIONS)
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/paper.json");
  ASSERT_TRUE(l.ok);
  const Model& model = l.scene.model;
  const StepOptions& opt = l.scene.options.step;
  geometry::FclDetector det(contact_world(model));
  State s = initial_state(model, l.scene.start);
  Workspace ws(model);
  StepReport rep;
  for (int k = 0; k < 1500; ++k)
    step(model, opt, opt.dt, &det, s, ws, rep);  // warm up: buffers grow
  expect_steps_allocate_nothing(model, opt, det, s, ws, rep, 500);
}

// The same with the friction of scales and implicit joint damping (engine/joint_damping.hpp).
TEST(NoAllocation, ScalesAndImplicitDampingStepsAllocateNothing) {
  if (!SNAKESIM_COUNT_ALLOCATIONS)
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/paper.json");
  ASSERT_TRUE(l.ok);
  Model model = l.scene.model;
  model.ground_friction.kind = FrictionLaw::Kind::Scales;
  model.ground_friction.mu_along = 0.05;
  model.ground_friction.mu_backward = 0.15;
  model.ground_friction.mu_across = 0.3;
  model.control.damping = ControlParams::Damping::Joint;
  model.control.implicit_damping = true;
  const StepOptions& opt = l.scene.options.step;
  geometry::FclDetector det(contact_world(model));
  State s = initial_state(model, l.scene.start);
  Workspace ws(model);
  StepReport rep;
  for (int k = 0; k < 3000; ++k) step(model, opt, opt.dt, &det, s, ws, rep);  // buffers grow
  expect_steps_allocate_nothing(model, opt, det, s, ws, rep, 500);
}

// Switches the counters on at its first sample at or after t_on and off when the run finishes
// (listed first, its on_sample and on_finish come before the other observers').
class CountFrom : public RunObserver {
 public:
  CountFrom(double rate, double t_on) : rate_(rate), t_on_(t_on) {}
  double sample_rate() const override { return rate_; }
  void on_sample(const Model&, const State& s, const std::vector<ContactForce>&) override {
    if (s.t < t_on_ || started_) return;
    started_ = true;
    steps_at_start_ = steps_;
    g_allocations = 0;
    g_mallocs = 0;
    allow_eigen_malloc(false);
    g_counting = true;
  }
  void on_step(const Model&, const State&, const StepReport&) override { ++steps_; }
  void on_finish(const Model&, const State&, const RunResult&) override {
    g_counting = false;
    allow_eigen_malloc(true);
  }
  long counted_steps() const { return started_ ? steps_ - steps_at_start_ : 0; }

 private:
  double rate_, t_on_;
  bool started_ = false;
  long steps_ = 0, steps_at_start_ = 0;
};

// The whole run loop with every output of `snakesim run --outputs all` (trajectory.csv with
// velocities, events, joints, contacts, energy and the ledger totals): after a warm-up of
// 1.5 s, the next second of steps, samples, ledgers, events and row writes allocates nothing.
TEST(NoAllocation, PaperRunWithAllOutputsAllocatesNothingAfterWarmUp) {
  if (!SNAKESIM_COUNT_ALLOCATIONS)
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/paper.json");
  ASSERT_TRUE(l.ok);
  const Model& model = l.scene.model;
  Options opt = l.scene.options;
  opt.run.duration = 2.5;
  const test::TempDir dir("snakesim_alloc_");
  const std::string d = dir.path.string();
  const double rate = opt.run.sample_rate;
  CountFrom counter(rate, 1.5);
  LedgerTotals totals;
  io::TrajectoryWriter traj(d + "/trajectory.csv", rate, true);
  io::EventWriter events(d + "/events.csv");
  io::JointWriter joints(d + "/joints.csv", rate);
  io::ContactWriter contacts(d + "/contacts.csv", rate);
  io::EnergyWriter energy(d + "/energy.csv", rate);
  geometry::FclDetector det(contact_world(model));
  State s = initial_state(model, l.scene.start);
  const RunResult r =
      run(model, opt, s, &det, {&counter, &totals, &traj, &events, &joints, &contacts, &energy});
  EXPECT_EQ(r.reason, StopReason::Completed);
  EXPECT_EQ(counter.counted_steps(), 1000);
  EXPECT_EQ(g_allocations.load(), 0) << "operator new calls in the last second of the run";
  EXPECT_EQ(g_mallocs.load(), 0) << "malloc calls in the last second of the run";
  // The outputs were written (so the counted second did write rows).
  EXPECT_EQ(traj.rows(), 251);
  EXPECT_GT(std::filesystem::file_size(dir.path / "contacts.csv"), 100000u);
  EXPECT_GT(totals.actuator_energy, 0.0);
}

// The counters see what they must: operator new (a workspace), Eigen's std::malloc (a dynamic
// matrix) and the aligned operator new (an over-aligned type), each on its own.
TEST(NoAllocation, CountersSeeEveryKindOfAllocation) {
  if (!SNAKESIM_COUNT_ALLOCATIONS)
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  const Model model;
  g_allocations = 0;
  g_mallocs = 0;
  g_counting = true;
  { Workspace other(model); }
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
  g_allocations = 0;
  g_mallocs = 0;
  g_counting = true;
  {
    Eigen::MatrixXd m(7, 9);  // Eigen: aligned_malloc -> std::malloc, not operator new
    m.setZero();
    g_sink = m.data();
  }
  g_counting = false;
  EXPECT_GT(g_mallocs.load(), 0) << "Eigen's std::malloc not seen";
  struct alignas(64) Wide {
    double v[8];
  };
  g_allocations = 0;
  g_counting = true;
  {
    Wide* w = new Wide();
    g_sink = w;
    delete w;
  }
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0) << "aligned operator new not seen";
}

}  // namespace
}  // namespace snake
