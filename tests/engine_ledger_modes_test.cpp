// step_ledger's contact modes (engine/ledger.cpp): stick when the end velocity's tangential
// speed hypot(w_T1^T u_E, w_T2^T u_E) is at most RunOptions::stick_velocity. The ledger decides
// most contacts from the squared speed and calls hypot only near the threshold; the mode must be
// hypot's everywhere, right at the threshold and an ulp either side of it included.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "engine/ledger.hpp"
#include "engine/stepper.hpp"

namespace snake {
namespace {

// One link, one frictional ground contact per speed pair (g1, g2): w_T1 = e_x, w_T2 = e_y of
// the link's translation, u_A = 0 and u_E = (g1, g2, 0, ...), so W_T^T u_E = (g1, g2); Lambda_N
// = 1 (carrying force) unless `open`.
StepOutput output_with(const std::vector<std::pair<double, double>>& speeds, bool open = false) {
  StepOutput out;
  const std::size_t n = speeds.size();
  out.u_A = Eigen::VectorXd::Zero(6 * static_cast<Eigen::Index>(n));
  out.u_E = Eigen::VectorXd::Zero(6 * static_cast<Eigen::Index>(n));
  out.Lambda = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const int link = static_cast<int>(k);  // a link of its own each (u_E per link)
    ContactPoint cp;
    cp.link = link;
    cp.target = kGroundFront;
    out.active.push_back(cp);
    ForceDirections W;
    W.w_N(2) = 1.0;
    W.w_T1(0) = 1.0;
    W.w_T2(1) = 1.0;
    out.W.push_back(W);
    out.active_key.push_back(contact_key(cp));
    ContactRows r;
    r.row = 3 * link;
    r.nrows = 3;
    r.mu = 0.5;
    out.rows.push_back(r);
    out.Lambda(r.row) = open ? 0.0 : 1.0;
    out.u_E(6 * link) = speeds[k].first;
    out.u_E(6 * link + 1) = speeds[k].second;
  }
  out.m = static_cast<int>(3 * n);
  return out;
}

TEST(EngineLedgerModes, StickOrSlipAsHypotSaysAtAndNearTheThreshold) {
  Model model;
  model.n = 1;  // no joints: the actuator terms stay 0
  RunOptions opt;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> speeds;
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
  for (double v : {1e-6, 1e-3, 0.37, 1e-140, 1e140}) {
    // Speeds from 0.5 v to 1.5 v in steps of 0.01 v, and within 64 ulps of v, in many directions.
    for (int i = -50; i <= 50; ++i) {
      const double s = v * (1.0 + 0.01 * i), a = angle(rng);
      speeds.push_back({s * std::cos(a), s * std::sin(a)});
      speeds.push_back({s, 0.0});
      speeds.push_back({0.0, -s});
    }
    double s = v;
    for (int i = 0; i < 64; ++i) s = std::nextafter(s, 0.0);
    for (int i = 0; i < 128; ++i, s = std::nextafter(s, inf)) {
      speeds.push_back({s, 0.0});
      const double a = angle(rng);
      speeds.push_back({s * std::cos(a), s * std::sin(a)});
    }
  }
  for (double v : {1e-6, 1e-3, 0.37, 1e-140, 1e140}) {
    opt.stick_velocity = v;
    const StepOutput out = output_with(speeds);
    StepLedger l(model);
    step_ledger(model, opt, out, 0.0, 1e-3, l);
    ASSERT_EQ(l.contacts.size(), speeds.size());
    long stick = 0, slip = 0, wrong = 0;
    for (std::size_t k = 0; k < speeds.size(); ++k) {
      const bool expect_stick = std::hypot(speeds[k].first, speeds[k].second) <= v;
      const ContactMode want = expect_stick ? ContactMode::Stick : ContactMode::Slip;
      (expect_stick ? stick : slip) += 1;
      if (l.contacts[k].mode != want && ++wrong <= 5)
        ADD_FAILURE() << "v " << v << ": speed (" << speeds[k].first << ", " << speeds[k].second
                      << ") gave " << contact_mode_name(l.contacts[k].mode);
    }
    EXPECT_EQ(wrong, 0) << "stick_velocity " << v;
    // Both sides of the threshold were tried at every stick_velocity (both at the scales of
    // their own v, and the far-off ones at once).
    EXPECT_GT(stick, 0);
    EXPECT_GT(slip, 0);
  }
}

TEST(EngineLedgerModes, OpenWithoutNormalImpulseAndNonFiniteSpeedsSlip) {
  Model model;
  model.n = 1;
  const RunOptions opt;
  StepLedger l(model);
  step_ledger(model, opt, output_with({{0.0, 0.0}, {1.0, 0.0}}, true), 0.0, 1e-3, l);
  ASSERT_EQ(l.contacts.size(), 2u);
  EXPECT_EQ(l.contacts[0].mode, ContactMode::Open);
  EXPECT_EQ(l.contacts[1].mode, ContactMode::Open);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  step_ledger(model, opt, output_with({{nan, 0.0}, {inf, nan}, {1e-300, 0.0}, {1e300, 1e300}}),
              0.0, 1e-3, l);
  ASSERT_EQ(l.contacts.size(), 4u);
  EXPECT_EQ(l.contacts[0].mode, ContactMode::Slip);  // hypot(NaN, 0) is NaN: not <= v
  EXPECT_EQ(l.contacts[1].mode, ContactMode::Slip);  // hypot(inf, NaN) is inf
  EXPECT_EQ(l.contacts[2].mode, ContactMode::Stick);
  EXPECT_EQ(l.contacts[3].mode, ContactMode::Slip);  // the squares overflow
}

}  // namespace
}  // namespace snake
