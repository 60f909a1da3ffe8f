// No heap allocation inside a time step: a counting global operator new, switched on only
// around the steps under test (it counts, it never fails, so the rest of the suite is unaffected).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "io/scene.hpp"

// AddressSanitizer brings its own operator new and delete (and their nothrow forms, which a
// replacement here would not cover): under it the counter is not installed and the test skips.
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
std::atomic<long> g_allocations{0};
}  // namespace

#if SNAKESIM_COUNT_ALLOCATIONS
// GCC sees free() on what it takes for operator new's pointer; both come from malloc here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return std::malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
#endif

namespace snake {
namespace {

TEST(NoAllocation, PaperSceneStepsAllocateNothing) {
  if (!SNAKESIM_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/paper.json");
  ASSERT_TRUE(l.ok);
  const Model& model = l.scene.model;
  const Options& opt = l.scene.options;
  geometry::FclDetector det(model);
  State s = initial_state(model, l.scene.start);
  Workspace ws(model);
  StepReport rep;
  for (int k = 0; k < 1500; ++k) step(model, opt, opt.dt, &det, s, ws, rep);  // warm up: buffers grow
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 500; ++k) step(model, opt, opt.dt, &det, s, ws, rep);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations in 500 steps";
  // The counter does count: building a workspace allocates.
  g_allocations = 0;
  g_counting = true;
  { Workspace other(model); }
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
}

}  // namespace
}  // namespace snake
