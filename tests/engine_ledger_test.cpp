// The step ledger (engine/ledger.hpp) and the files made from it (output/ledger_writers.hpp):
// contact impulses that integrate exactly (the weight check), an energy balance that closes to
// the scheme's accuracy, no losses without contacts, a slide's friction loss equal to its lost
// kinetic energy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/contact.hpp"
#include "engine/dynamics.hpp"
#include "engine/kinematics.hpp"
#include "engine/ledger.hpp"
#include "geometry/fcl_detector.hpp"
#include "output/ledger_writers.hpp"
#include "scene/scene.hpp"
#include "sim/driver.hpp"
#include "test_temp_dir.hpp"
#include "tests/support/files.hpp"
#include "tests/support/scenes.hpp"

namespace snake {
namespace {

io::Scene scene(const std::string& name) { return scenes::asset_scene(name); }

using test::Csv;
using test::read_csv;

// Runs `s` with a ContactWriter and an EnergyWriter into `dir`; returns the final state.
State run_with_ledger(const io::Scene& s, const std::string& dir, LedgerTotals& totals,
                      RunResult* result = nullptr) {
  io::ContactWriter contacts(dir + "/contacts.csv", s.options.run.sample_rate);
  io::EnergyWriter energy(dir + "/energy.csv", s.options.run.sample_rate);
  std::unique_ptr<geometry::FclDetector> det;
  if (!s.model.obstacles.empty())
    det = std::make_unique<geometry::FclDetector>(contact_world(s.model));
  State state = initial_state(s.model, s.start);
  const RunResult r = run(s.model, s.options, state, det.get(), {&totals, &contacts, &energy});
  EXPECT_EQ(r.reason, StopReason::Completed) << r.message;
  EXPECT_TRUE(contacts.error().empty()) << contacts.error();
  if (result) *result = r;
  return state;
}

// A snake dropped from 2 cm onto open ground, then running the paper's gait: the vertical
// contact forces of contacts.csv, integrated over their intervals, equal the weight times the
// time plus the final vertical momentum (the joints' impulses cancel between links). Sample
// rates that cut steps (30 Hz with dt = 1e-3) must integrate exactly too.
TEST(Ledger, WeightCheckContactForcesIntegrateToWeightTimesTimePlusMomentum) {
  for (double rate : {100.0, 30.0}) {
    io::Scene s = scene("open_ground.json");
    s.start.height = 0.02;
    s.options.run.duration = 1.5;
    s.options.run.sample_rate = rate;
    test::TempDir dir("ledger_weight_");
    LedgerTotals totals;
    const State end = run_with_ledger(s, dir.path.string(), totals);
    const Csv c = read_csv((dir.path / "contacts.csv").string());
    ASSERT_GT(c.rows.size(), 100u);
    const int it = c.col("t"), inz = c.col("nz"), ifn = c.col("fn"), iftz = c.col("ft_z");
    // Interval of each row: from the previous sample time (rows of one t share it).
    std::vector<double> times{0.0};
    for (double t = 1.0 / rate; t < s.options.run.duration - 1e-12; t += 1.0 / rate)
      times.push_back(t);
    double impulse_z = 0.0;
    for (const auto& r : c.rows) {
      const double t = std::stod(r[it]);
      double t_prev = 0.0;
      for (double ts : times)
        if (ts < t - 1e-9) t_prev = ts;
      impulse_z += (std::stod(r[ifn]) * std::stod(r[inz]) + std::stod(r[iftz])) * (t - t_prev);
    }
    const double M = s.model.link.m * s.model.n, g = -s.model.gravity.z();
    double P_z = 0.0;
    for (int i = 0; i < s.model.n; ++i) P_z += s.model.link.m * end.u(6 * i + 2);
    const double expected = M * g * s.options.run.duration + P_z;
    std::printf("weight check, rate %g Hz: %.17g N s against %.17g (relative %.3g)\n", rate,
                impulse_z, expected, impulse_z / expected - 1.0);
    EXPECT_NEAR(impulse_z / expected, 1.0, 1e-9)
        << "rate " << rate << ": " << impulse_z << " N s against " << expected;
    // The same from the run's totals.
    double total_z = 0.0;
    for (const Vec3& P : totals.impulse) total_z += P.z();
    EXPECT_NEAR(total_z / expected, 1.0, 1e-12);
  }
}

// The largest |balance error| of the paper scene's first 3 s shrinks when dt halves, and is a
// small fraction of the actuator energy.
TEST(Ledger, BalanceErrorShrinksWhenDtHalves) {
  double err[2], act[2];
  int k = 0;
  for (double dt : {2e-3, 1e-3}) {
    io::Scene s = scene("paper.json");
    s.options.run.duration = 3.0;
    s.options.step.dt = dt;
    test::TempDir dir("ledger_dt_");
    LedgerTotals totals;
    run_with_ledger(s, dir.path.string(), totals);
    err[k] = totals.max_balance_error;
    act[k] = totals.actuator_energy;
    ++k;
  }
  std::printf(
      "max |balance error| %.4g J at dt = 2e-3 (actuator energy %.4g J), %.4g J at 1e-3 "
      "(%.4g J)\n",
      err[0], act[0], err[1], act[1]);
  EXPECT_LT(err[1], 0.75 * err[0]) << err[0] << " J at dt = 2e-3, " << err[1] << " J at 1e-3";
  EXPECT_LT(err[1], 0.05 * act[1]);
  EXPECT_GT(act[1], 1.0);
}

// A free chain (no ground, no obstacles, no control) in gravity with a tumbling start: no
// friction and no impact loss, no actuator work, and the balance closes to the gyroscopic
// term's first-order error.
TEST(Ledger, FreeChainHasNoLosses) {
  io::Scene s = scene("open_ground.json");
  s.model.has_ground = false;
  s.model.gait.type = GaitParams::Type::None;
  s.model.control = ControlParams{0.0, 0.0, 0.0, 0.0};
  s.options.run.duration = 1.0;
  s.start.velocity = Vec3(0.3, -0.2, 1.0);
  test::TempDir dir("ledger_free_");
  LedgerTotals totals;
  run_with_ledger(s, dir.path.string(), totals);
  EXPECT_EQ(totals.friction_loss, 0.0);
  EXPECT_EQ(totals.impact_loss, 0.0);
  EXPECT_EQ(totals.actuator_work, 0.0);
  const double E = totals.kinetic_start;
  EXPECT_GT(E, 1.0);
  EXPECT_LT(totals.max_balance_error, 1e-9 * E);
  // energy.csv: the same ledger, row by row.
  const Csv c = read_csv((dir.path / "energy.csv").string());
  ASSERT_EQ(c.rows.size(), 101u);
  for (const auto& r : c.rows) {
    EXPECT_EQ(std::stod(r[c.col("friction_loss")]), 0.0);
    EXPECT_EQ(std::stod(r[c.col("impact_loss")]), 0.0);
    EXPECT_LT(std::abs(std::stod(r[c.col("balance_error")])), 1e-9 * E);
  }
}

// A straight snake sliding along its axis on the ground, held straight, comes to rest: its
// friction loss is the kinetic energy it lost.
TEST(Ledger, SlideFrictionLossEqualsLostKineticEnergy) {
  io::Scene s = scene("open_ground.json");
  s.model.gait.type = GaitParams::Type::None;
  s.options.run.duration = 0.8;
  s.start.velocity = Vec3(1.0, 0.3, 0.0);
  test::TempDir dir("ledger_slide_");
  LedgerTotals totals;
  run_with_ledger(s, dir.path.string(), totals);
  const double lost = totals.kinetic_start - totals.kinetic;
  std::printf("slide: friction loss %.12g J, lost kinetic energy %.12g J\n", totals.friction_loss,
              lost);
  EXPECT_GT(lost, 0.5 * totals.kinetic_start);
  EXPECT_NEAR(totals.friction_loss / lost, 1.0, 1e-8)
      << "friction " << totals.friction_loss << " J, lost " << lost << " J, impact "
      << totals.impact_loss << " J, actuator " << totals.actuator_work << " J";
}

// StepSplit: fractions of a step cut by samples add up to one.
TEST(Ledger, StepSplitFractionsAddUpToOne) {
  StepSplit s;
  EXPECT_EQ(s.begin(0.0, 1e-3), 0.0);
  const double a = s.take(0.25e-3), b = s.take(0.75e-3);
  EXPECT_NEAR(a, 0.25, 1e-12);
  EXPECT_NEAR(b, 0.5, 1e-12);
  EXPECT_NEAR(s.begin(1e-3, 2e-3), 0.25, 1e-12);
  EXPECT_EQ(s.take(2e-3), 1.0);
  EXPECT_EQ(s.take(2e-3), 0.0);
  EXPECT_EQ(s.begin(2e-3, 3e-3), 0.0);
}

}  // namespace
}  // namespace snake
