// The Simulation facade (sim/simulation.hpp) against run(): the same states at step ends, bit for
// bit; the summary's statistics; scene errors as exceptions; a run that goes wrong stops.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/contact.hpp"
#include "engine/gait.hpp"
#include "engine/kinematics.hpp"
#include "geometry/fcl_detector.hpp"
#include "sim/driver.hpp"
#include "sim/run_dir.hpp"
#include "sim/simulation.hpp"
#include "support/files.hpp"
#include "test_temp_dir.hpp"

namespace snake {
namespace {

const std::string kPaper = std::string(SNAKESIM_ASSETS) + "/scenes/paper.json";

struct LastState : RunObserver {
  State s;
  void on_finish(const Model&, const State& st, const RunResult&) override { s = st; }
};

// Samples at k / rate and the final time, each with its state.
struct Samples : RunObserver {
  std::vector<State> at;
  int finishes = 0;
  double sample_rate() const override { return 30.0; }
  void on_sample(const Model&, const State& st, const std::vector<ContactForce>&) override {
    at.push_back(st);
  }
  void on_finish(const Model&, const State&, const RunResult&) override { ++finishes; }
};

// Observers on the Simulation (the driver of `snakesim run`) get the samples run() gives, bit
// for bit, including the interpolated ones between step ends and the last one at the end.
TEST(Simulation, ObserversSampleExactlyAsRun) {
  io::Scene scene = load_scene_or_throw(kPaper);
  scene.options.run.duration = 0.2505;  // the last step cut short, the last sample there
  State ref = initial_state(scene.model, scene.start);
  geometry::FclDetector det(contact_world(scene.model));
  Samples a, b;
  run(scene.model, scene.options, ref, &det, {&a});
  Simulation sim(scene);
  sim.add_observer(&b);
  ASSERT_TRUE(sim.run(0.2505));
  const RunResult r = sim.finish();
  EXPECT_EQ(r.steps, 251);
  EXPECT_EQ(b.finishes, 1);
  ASSERT_EQ(a.at.size(), 9u);  // 0, 1/30, ..., 7/30, then 0.2505
  ASSERT_EQ(b.at.size(), a.at.size());
  for (size_t k = 0; k < a.at.size(); ++k) {
    EXPECT_EQ(b.at[k].t, a.at[k].t) << k;
    EXPECT_TRUE(b.at[k].q == a.at[k].q) << k;
  }
  EXPECT_DOUBLE_EQ(b.at.back().t, 0.2505);
  sim.finish();  // detached: no second on_finish
  EXPECT_EQ(b.finishes, 1);
}

// The stop flag ends the run before its next step, as a signal does for `snakesim run`.
TEST(Simulation, StopFlagInterruptsTheRun) {
  Simulation sim(load_scene_or_throw(kPaper));
  std::atomic<bool> stop{false};
  sim.set_stop_flag(&stop);
  ASSERT_TRUE(sim.step(10));
  stop.store(true);
  EXPECT_FALSE(sim.run(1.0));
  EXPECT_EQ(sim.steps(), 10);
  EXPECT_EQ(sim.summary().reason, StopReason::Interrupted);
  EXPECT_NE(sim.summary().message.find("interrupted at t = 0.01 s"), std::string::npos)
      << sim.summary().message;
}

// summary.json is made in one place (sim/run_dir.hpp's summary_text): the run folder's and the
// facade's are the same JSON but for the timing fields (and the command line, empty here too).
TEST(Simulation, SummaryJsonIsTheRunFoldersSummary) {
  io::Scene scene = load_scene_or_throw(kPaper);
  scene.options.run.duration = 0.3;
  test::TempDir d;
  RunRequest req;
  req.out_dir = d.str();
  std::string error;
  const RunResult r = run_to_dir(scene, req, error);
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_EQ(r.steps, 300);
  Simulation sim(scene);
  ASSERT_TRUE(sim.run(0.3));
  nlohmann::json folder = nlohmann::json::parse(test::read_file(d.file("summary.json")));
  nlohmann::json facade = nlohmann::json::parse(sim.summary_json());
  for (nlohmann::json* j : {&folder, &facade}) {
    j->erase("wall_seconds");
    j->erase("step_microseconds");
  }
  EXPECT_EQ(folder["steps"], 300);
  EXPECT_EQ(folder, facade) << folder.dump(1) << "\n" << facade.dump(1);
}

TEST(Simulation, StepsExactlyAsRun) {
  io::Scene scene = load_scene_or_throw(kPaper);
  scene.options.run.duration = 0.5;
  State ref = initial_state(scene.model, scene.start);
  geometry::FclDetector det(contact_world(scene.model));
  LastState last;
  const RunResult r = run(scene.model, scene.options, ref, &det, {&last});

  Simulation sim(scene);
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(sim.step(100));
  EXPECT_EQ(sim.steps(), 500);
  EXPECT_EQ(sim.time(), ref.t);
  EXPECT_TRUE(sim.state().q == ref.q) << (sim.state().q - ref.q).cwiseAbs().maxCoeff();
  EXPECT_TRUE(sim.state().u == ref.u) << (sim.state().u - ref.u).cwiseAbs().maxCoeff();
  const RunResult s = sim.summary();
  EXPECT_EQ(s.steps, r.steps);
  EXPECT_EQ(s.max_residual, r.max_residual);
  EXPECT_EQ(s.max_penetration, r.max_penetration);
  EXPECT_EQ(s.mean_iterations, r.mean_iterations);
  EXPECT_TRUE(s.cg_end == r.cg_end);
  EXPECT_EQ(s.reason, StopReason::Completed);
}

// A duration that is not a multiple of dt: run() cuts its last step to the end, and so does
// Simulation::run; the next step ends on the grid t_0 + (k + 1) dt again.
TEST(Simulation, RunCutsTheLastStepAsRunDoes) {
  io::Scene scene = load_scene_or_throw(kPaper);
  scene.options.run.duration = 0.2505;
  State ref = initial_state(scene.model, scene.start);
  geometry::FclDetector det(contact_world(scene.model));
  LastState last;
  const RunResult r = run(scene.model, scene.options, ref, &det, {&last});
  Simulation sim(scene);
  ASSERT_TRUE(sim.run(0.2505));
  EXPECT_EQ(sim.steps(), r.steps);
  EXPECT_EQ(sim.steps(), 251);
  EXPECT_EQ(sim.time(), ref.t);
  EXPECT_TRUE(sim.state().q == ref.q) << (sim.state().q - ref.q).cwiseAbs().maxCoeff();
  EXPECT_TRUE(sim.state().u == ref.u);
  EXPECT_NEAR(sim.next_step_end(), 0.251, 1e-15);
  ASSERT_TRUE(sim.step(1));
  EXPECT_NEAR(sim.time(), 0.251, 1e-15);
}

TEST(Simulation, JointAnglesAndContacts) {
  Simulation sim(load_scene_or_throw(kPaper));
  EXPECT_TRUE(sim.contacts().empty());
  ASSERT_TRUE(sim.run(1.0));
  const Eigen::MatrixX2d a = sim.joint_angles();
  ASSERT_EQ(a.rows(), 10);
  // The gait bends the joints by about its amplitude (30 deg), the snake stays flat.
  EXPECT_GT(a.col(0).cwiseAbs().maxCoeff(), 0.3);
  EXPECT_LT(a.col(1).cwiseAbs().maxCoeff(), 0.05);
  double fn = 0.0;
  for (const io::ContactRow& c : sim.contacts())
    if (c.target < 0) fn += c.fn;
  EXPECT_NEAR(fn, 11 * 7.0 * 9.81, 0.2 * 11 * 7.0 * 9.81);  // the ground carries the weight
}

// A ledger kept without its contact list (set_ledger_contacts(false), what `snakesim run` does
// without contacts.csv) gives the same totals bit for bit, and contacts() makes the same rows
// from the last step; the list comes back when it is switched on again.
TEST(Simulation, LedgerWithoutContactListKeepsTotalsAndContacts) {
  Simulation listed(load_scene_or_throw(kPaper)), bare(load_scene_or_throw(kPaper));
  bare.set_ledger_contacts(false);
  ASSERT_TRUE(listed.run(0.5));
  ASSERT_TRUE(bare.run(0.5));
  const LedgerTotals &a = listed.totals(), &b = bare.totals();
  EXPECT_EQ(a.actuator_work, b.actuator_work);
  EXPECT_EQ(a.actuator_energy, b.actuator_energy);
  EXPECT_EQ(a.friction_loss, b.friction_loss);
  EXPECT_EQ(a.impact_loss, b.impact_loss);
  EXPECT_EQ(a.max_balance_error, b.max_balance_error);
  ASSERT_EQ(a.impulse.size(), b.impulse.size());
  for (std::size_t k = 0; k < a.impulse.size(); ++k) {
    EXPECT_TRUE(a.impulse[k] == b.impulse[k]) << k;
    EXPECT_EQ(a.horizontal_impulse[k], b.horizontal_impulse[k]) << k;
  }
  const std::vector<io::ContactRow> ca = listed.contacts(), cb = bare.contacts();
  ASSERT_GE(ca.size(), 11u);  // the ground carries the snake
  ASSERT_EQ(ca.size(), cb.size());
  for (std::size_t k = 0; k < ca.size(); ++k) {
    EXPECT_EQ(ca[k].link, cb[k].link);
    EXPECT_EQ(ca[k].target, cb[k].target);
    EXPECT_TRUE(ca[k].point == cb[k].point);
    EXPECT_EQ(ca[k].fn, cb[k].fn);
    EXPECT_TRUE(ca[k].ft == cb[k].ft);
    EXPECT_EQ(ca[k].mode, cb[k].mode);
  }
  bare.set_ledger_contacts(true);
  ASSERT_TRUE(bare.step(1));
  ASSERT_TRUE(listed.step(1));
  EXPECT_EQ(bare.contacts().size(), listed.contacts().size());
}

// The built-in gait's references from a plugged-in controller (eq. 63 at t_M, as the stepper
// evaluates it) drive the snake as the gait itself does.
struct GaitAsController final : Controller {
  void command(const ControlInput& in, JointCommand* out) override {
    for (int j = 0; j + 1 < in.model.n; ++j)
      out[j] = {alpha_h_ref(in.model.gait, j, in.t), alpha_v_ref(in.model.gait, j, in.t)};  // (63)
  }
};

TEST(Simulation, ControllerSeamDrivesTheJointsLikeTheGait) {
  Simulation builtin(load_scene_or_throw(kPaper)), plugged(load_scene_or_throw(kPaper));
  GaitAsController gait;
  plugged.set_controller(&gait);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(builtin.step(1) && plugged.step(1));
    worst =
        std::max(worst, (builtin.joint_angles() - plugged.joint_angles()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(plugged.joint_angles().col(0).cwiseAbs().maxCoeff(), 0.3);
  // Zero references held by set_joint_reference replace the gait: as the `none` gait.
  Simulation held(load_scene_or_throw(kPaper));
  Simulation straight(load_scene_or_throw(kPaper, {{"gait.type", "none"}}));
  std::vector<double> h(10, 0.0), v(10, 0.0);
  held.set_joint_reference(h.data(), 10, v.data(), 10);
  ASSERT_TRUE(held.run(1.0) && straight.run(1.0));
  EXPECT_LT((held.joint_angles() - straight.joint_angles()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(held.set_joint_reference(h.data(), 3, v.data(), 10), std::invalid_argument);
}

TEST(Simulation, SceneErrorsCarryTheValidatorsMessages) {
  test::TempDir dir("sim_scene_");
  const std::string path = dir.write("bad.json", R"({"snake": {"radius": -1, "links": 0}})");
  try {
    load_scene_or_throw(path);
    FAIL() << "no exception";
  } catch (const SceneError& e) {
    const io::SceneLoad load = io::load_scene(path);
    EXPECT_EQ(e.errors(), load.errors);
    EXPECT_NE(std::string(e.what()).find("snake.radius: must be > 0"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(load_scene_or_throw(kPaper, {{"gait.amplitude_deg", "\"x\""}}), SceneError);
  const io::Scene s =
      load_scene_or_throw(kPaper, {{"gait.amplitude_deg", "20"}, {"obstacles.0.radius", "0.1"}});
  EXPECT_NEAR(s.model.gait.A_h, 20.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(s.model.obstacles[0].radius, 0.1);
}

TEST(Simulation, StopsLikeRunWhenItGoesWrong) {
  io::Scene scene = load_scene_or_throw(kPaper);
  scene.options.run.stop_penetration = 1e-12;  // the first contact with an obstacle exceeds it
  Simulation sim(scene);
  EXPECT_FALSE(sim.run(20.0));
  EXPECT_TRUE(sim.stopped());
  EXPECT_EQ(sim.summary().reason, StopReason::Penetration);
  const long steps = sim.steps();
  EXPECT_FALSE(sim.step(10));
  EXPECT_EQ(sim.steps(), steps);
}

TEST(Simulation, RestoreContinuesBitForBit) {
  Simulation sim(load_scene_or_throw(kPaper));
  EXPECT_EQ(sim.links(), 11);
  EXPECT_EQ(sim.dt(), 0.001);
  ASSERT_TRUE(sim.run(2.5));  // on the obstacles: warm starts of obstacle contacts in the store
  const Simulation::Snapshot snap = sim.save();
  ASSERT_TRUE(sim.step(400));
  const State after = sim.state();
  const RunResult r_after = sim.summary();
  ASSERT_TRUE(sim.step(77));
  sim.restore(snap);
  EXPECT_EQ(sim.time(), snap.time());
  EXPECT_EQ(sim.steps(), 2500);
  ASSERT_TRUE(sim.step(400));
  EXPECT_EQ(sim.state().t, after.t);
  EXPECT_TRUE(sim.state().q == after.q);
  EXPECT_TRUE(sim.state().u == after.u);
  EXPECT_EQ(sim.summary().max_residual, r_after.max_residual);
  EXPECT_EQ(sim.summary().steps, r_after.steps);
}

TEST(Simulation, ResetAndSetStateStartAfresh) {
  Simulation fresh(load_scene_or_throw(kPaper)), sim(load_scene_or_throw(kPaper));
  const State start = fresh.state();
  ASSERT_TRUE(fresh.run(0.5));
  ASSERT_TRUE(sim.run(1.7));
  sim.reset();
  EXPECT_EQ(sim.steps(), 0);
  ASSERT_TRUE(sim.run(0.5));
  EXPECT_TRUE(sim.state().q == fresh.state().q);
  const double t0 = 0.0;
  sim.set_state(start.q, start.u, &t0);  // the start again, warm starts cleared
  ASSERT_TRUE(sim.run(0.5));
  EXPECT_TRUE(sim.state().q == fresh.state().q);
  EXPECT_TRUE(sim.state().u == fresh.state().u);
  EXPECT_THROW(sim.set_state(start.q.head(7), start.u), std::invalid_argument);
}

TEST(Simulation, RefusesBadDurationsAndReentrantSteps) {
  Simulation sim(load_scene_or_throw(kPaper));
  EXPECT_THROW(sim.run(std::nan("")), std::invalid_argument);
  EXPECT_THROW(sim.run(INFINITY), std::invalid_argument);
  EXPECT_THROW(sim.run(-1.0), std::invalid_argument);
  EXPECT_THROW(sim.step(-1), std::invalid_argument);
  // A controller that steps its own simulation: refused (SimulationBusy), state unchanged.
  struct Reentrant : Controller {
    Simulation* sim = nullptr;
    void command(const ControlInput& in, JointCommand* out) override {
      for (int j = 0; j < in.model.n - 1; ++j) out[j] = {};
      sim->step();
    }
  } c;
  c.sim = &sim;
  sim.set_controller(&c);
  const State before = sim.state();
  EXPECT_THROW(sim.step(), SimulationBusy);
  EXPECT_TRUE(sim.state().q == before.q);
  EXPECT_FALSE(sim.busy());
  // A poll that asks to stop ends step(n) after the first step.
  sim.set_controller(nullptr);
  int polls = 0;
  sim.set_poll([&polls] { return ++polls > 0; }, 0.0);
  ASSERT_TRUE(sim.step(1000));
  EXPECT_TRUE(sim.interrupted());
  EXPECT_EQ(sim.steps(), 1);
  EXPECT_EQ(polls, 1);
}

}  // namespace
}  // namespace snake
