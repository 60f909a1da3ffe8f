// The driver (sim/driver.hpp: run() and an observer joining mid-run) and the engine's pieces of a
// run (engine/runner.hpp) on their own: the sample schedule and observer calls on a free fall
// (exact for the Moreau midpoint scheme), the interrupt flag, the stop checks and the
// interpolation between step ends.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <vector>

#include "engine/kinematics.hpp"
#include "sim/driver.hpp"

namespace snake {
namespace {

// Records what the run tells it.
struct Recorder : RunObserver {
  double rate = 0.0;
  int starts = 0, steps = 0, finishes = 0;
  std::vector<double> sample_t, sample_z;
  std::atomic<bool>* stop_after = nullptr;
  int stop_steps = 0;
  RunResult finished;
  double sample_rate() const override { return rate; }
  void on_start(const Model&, const Options&, const State&) override { ++starts; }
  void on_sample(const Model& m, const State& s, const std::vector<ContactForce>&) override {
    sample_t.push_back(s.t);
    sample_z.push_back(center_of_gravity(m, s.q).z());
  }
  void on_step(const Model&, const State&, const StepReport&) override {
    if (++steps == stop_steps && stop_after) stop_after->store(true);
  }
  void on_finish(const Model&, const State&, const RunResult& r) override {
    ++finishes;
    finished = r;
  }
};

Model falling_snake() {
  Model m;
  m.has_ground = false;
  m.gait.type = GaitParams::Type::None;
  return m;
}

// Free fall from rest: z(t) = z0 - g t^2 / 2, which the midpoint scheme integrates exactly.
// Samples at k / rate (interpolated between step ends) and one at the final time.
TEST(EngineRunner, FreeFallSamplesAndObserverCalls) {
  const Model model = falling_snake();
  Options opt;
  opt.run.duration = 0.1;
  State s = initial_state(model, StartParams{});
  const double z0 = center_of_gravity(model, s.q).z(), g = -model.gravity.z();
  Recorder rec;
  rec.rate = 15.0;  // samples at 0, 1/15 s, then the final time 0.1 s
  const RunResult r = run(model, opt, s, nullptr, {&rec});
  EXPECT_EQ(r.reason, StopReason::Completed);
  EXPECT_EQ(r.steps, 100);
  EXPECT_DOUBLE_EQ(r.t_end, 0.1);
  EXPECT_EQ(rec.starts, 1);
  EXPECT_EQ(rec.steps, 100);
  EXPECT_EQ(rec.finishes, 1);
  EXPECT_EQ(rec.finished.steps, 100);
  ASSERT_EQ(rec.sample_t.size(), 3u);
  EXPECT_EQ(rec.sample_t[0], 0.0);
  EXPECT_NEAR(rec.sample_t[1], 1.0 / 15.0, 1e-15);
  EXPECT_DOUBLE_EQ(rec.sample_t[2], 0.1);
  for (std::size_t k = 0; k < rec.sample_t.size(); ++k) {
    const double t = rec.sample_t[k];
    // Linear interpolation between step ends is off by at most g dt^2 / 8.
    EXPECT_NEAR(rec.sample_z[k], z0 - 0.5 * g * t * t, g * opt.step.dt * opt.step.dt / 8 + 1e-12)
        << t;
  }
  EXPECT_NEAR(r.cg_end.z(), z0 - 0.5 * g * 0.01, 1e-12);
  EXPECT_NEAR(r.cg_start.z(), z0, 0.0);
}

// The interrupt flag ends the run before the next step.
TEST(EngineRunner, InterruptStopsBeforeTheNextStep) {
  const Model model = falling_snake();
  Options opt;
  opt.run.duration = 1.0;
  State s = initial_state(model, StartParams{});
  std::atomic<bool> stop{false};
  Recorder rec;
  rec.stop_after = &stop;
  rec.stop_steps = 10;
  const RunResult r = run(model, opt, s, nullptr, {&rec}, &stop);
  EXPECT_EQ(r.reason, StopReason::Interrupted);
  EXPECT_EQ(r.steps, 10);
  EXPECT_NEAR(r.t_end, 0.010, 1e-15);
  EXPECT_EQ(rec.finishes, 1);
}

// An observer that joins the driver mid-run: its first sample at the join, then k / rate from
// there and the final time; free fall is exact, so every sample is z0 - g t^2 / 2.
TEST(EngineRunner, ObserverJoiningMidRunSamplesFromThere) {
  const Model model = falling_snake();
  Options opt;
  const State s0 = initial_state(model, StartParams{});
  const double z0 = center_of_gravity(model, s0.q).z(), g = -model.gravity.z();
  Driver d(model, opt, nullptr, s0);
  ASSERT_TRUE(d.steps(25));  // t = 0.025 s
  Recorder rec;
  rec.rate = 40.0;
  d.add_observer(&rec);
  ASSERT_TRUE(d.run_until(0.1));
  const RunResult r = d.finish();
  EXPECT_EQ(r.steps, 100);
  EXPECT_EQ(rec.starts, 1);
  EXPECT_EQ(rec.steps, 75);
  EXPECT_EQ(rec.finishes, 1);
  const std::vector<double> want{0.025, 0.05, 0.075, 0.1};
  ASSERT_EQ(rec.sample_t.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) {
    EXPECT_NEAR(rec.sample_t[k], want[k], 1e-12) << k;
    const double t = rec.sample_t[k];
    EXPECT_NEAR(rec.sample_z[k], z0 - 0.5 * g * t * t, 1e-12) << "t = " << t;
  }
}

// keep_going: each stop check on its own.
TEST(EngineRunner, StopChecks) {
  const RunOptions opt;
  StepReport rep;
  RunTally tally;
  RunResult res;
  EXPECT_TRUE(keep_going(opt, rep, 1.0, tally, res));
  EXPECT_EQ(res.reason, StopReason::Completed);

  tally.unconverged_run = opt.stop_unconverged_steps;
  EXPECT_FALSE(keep_going(opt, rep, 1.0, tally, res));
  EXPECT_EQ(res.reason, StopReason::Unconverged);
  tally.unconverged_run = 0;

  res = RunResult{};
  rep.joint_gap = 2.0 * opt.stop_joint_gap;
  EXPECT_FALSE(keep_going(opt, rep, 1.0, tally, res));
  EXPECT_EQ(res.reason, StopReason::JointGap);
  rep.joint_gap = 0.0;

  res = RunResult{};
  rep.min_gap = -2.0 * opt.stop_penetration;
  EXPECT_FALSE(keep_going(opt, rep, 1.0, tally, res));
  EXPECT_EQ(res.reason, StopReason::Penetration);
  EXPECT_NE(res.message.find("penetration"), std::string::npos) << res.message;
}

// interpolate: positions and velocities linear, Euler parameters normalised.
TEST(EngineRunner, InterpolateBetweenStepEnds) {
  Model model;
  model.n = 1;
  State a, b, out;
  a.t = 1.0;
  b.t = 2.0;
  a.q.resize(7);
  b.q.resize(7);
  a.q << 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0;
  const double h = std::sqrt(0.5);
  b.q << 2.0, 4.0, 6.0, h, 0.0, 0.0, h;  // a quarter turn about z
  a.u = Vec6::Zero();
  b.u = Vec6::Constant(2.0);
  interpolate(model, a, b, 0.25, out);
  EXPECT_DOUBLE_EQ(out.t, 1.25);
  EXPECT_NEAR((out.q.head<3>() - Vec3(0.5, 1.0, 1.5)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(out.q.segment<4>(3).norm(), 1.0, 1e-15);
  EXPECT_NEAR((out.u - Vec6::Constant(0.5)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace snake
