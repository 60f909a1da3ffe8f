// The inclined ground (Model::ground_frame): a slide on the inclined plane is the slide on flat
// ground under gravity tilted the other way, seen in the plane's frame; stiction below atan(mu)
// and sliding at g (sin - mu cos) above it, with gravity vertical.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/ground.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "tests/support/scenes.hpp"

namespace snake {
namespace {

constexpr double kDeg = M_PI / 180.0;

using scenes::straight_snake;

State simulate(const Model& model, const StepOptions& opt, State s, double t) {
  Workspace ws(model);
  StepReport rep;
  const long n = std::lround(t / opt.dt);
  for (long k = 0; k < n; ++k) {
    step(model, opt, opt.dt, nullptr, s, ws, rep);
    EXPECT_TRUE(rep.converged) << "step " << k;
    EXPECT_GT(rep.min_gap, -1e-9) << "step " << k;
  }
  return s;
}

// The state `s` of the flat world rotated by F into the inclined one.
State rotate_state(const Mat3& F, const State& s, int n) {
  State r = s;
  for (int i = 0; i < n; ++i) {
    r.q.segment<3>(7 * i) = F * s.q.segment<3>(7 * i);
    r.q.segment<4>(7 * i + 3) = euler_parameters(F * rotation(s.q.segment<4>(7 * i + 3)));
    r.u.segment<3>(6 * i) = F * s.u.segment<3>(6 * i);  // omega is in B_i: unchanged
  }
  return r;
}

TEST(Slope, InclinedPlaneAgreesWithTiltedGravityInThePlaneFrame) {
  const double slope = 8.0 * kDeg, downhill = 30.0 * kDeg;
  Model inclined = straight_snake(0.1);
  set_ground_slope(inclined, slope, downhill);
  const Mat3& F = inclined.ground_frame;
  Model flat = straight_snake(0.1);
  flat.gravity = F.transpose() * inclined.gravity;  // gravity seen in the plane's frame
  StartParams st;
  st.heading = 70.0 * kDeg;  // not along the fall line: the slide turns
  st.velocity = Vec3(0.3, -0.2, 0.0);
  StepOptions opt;
  const State f0 = initial_state(flat, st);
  const State i0 = rotate_state(F, f0, flat.n);
  const State f1 = simulate(flat, opt, f0, 1.5);
  const State i1 = simulate(inclined, opt, i0, 1.5);
  double worst = 0.0;
  for (int i = 0; i < flat.n; ++i)
    worst =
        std::max(worst, (F.transpose() * i1.q.segment<3>(7 * i) - f1.q.segment<3>(7 * i)).norm());
  std::printf("inclined plane vs tilted gravity after 1.5 s: %.2e m; slid %.3f m\n", worst,
              (center_of_gravity(flat, f1.q) - center_of_gravity(flat, f0.q)).norm());
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT((center_of_gravity(flat, f1.q) - center_of_gravity(flat, f0.q)).norm(), 0.1);
}

TEST(Slope, StraightStartLiesOnTheInclinedPlane) {
  Model model = straight_snake(0.1);
  set_ground_slope(model, 20.0 * kDeg, -45.0 * kDeg);
  StartParams st;
  st.position = Eigen::Vector2d(1.0, 2.0);
  st.heading = 10.0 * kDeg;
  st.height = 0.02;
  const State s = initial_state(model, st);
  for (int i = 0; i < model.n; ++i) {
    const LinkPose P = link_pose(s.q, i);
    EXPECT_NEAR(ground_gap(model, P, i, true), 0.02, 1e-14);
    EXPECT_NEAR(ground_gap(model, P, i, false), 0.02, 1e-14);
  }
  const Vec3 cg = center_of_gravity(model, s.q);
  const Vec3 n = model.ground_frame.col(2);
  EXPECT_NEAR((cg - (0.02 + model.link.L_SC) * n).head<2>().x(), 1.0, 1e-12);
  EXPECT_NEAR((cg - (0.02 + model.link.L_SC) * n).head<2>().y(), 2.0, 1e-12);
}

// Distance moved along the downhill direction of the plane (and across it).
struct Slide {
  double down = 0.0, across = 0.0, speed = 0.0;
};
Slide slide(double mu, double deg, double T, double tolerance = 1e-10) {
  Model model = straight_snake(mu);
  const double downhill = 140.0 * kDeg;
  set_ground_slope(model, deg * kDeg, downhill);
  StepOptions opt;
  opt.tolerance = tolerance;
  StartParams st;
  st.heading = 25.0 * kDeg;
  const State s0 = initial_state(model, st);
  const State s1 = simulate(model, opt, s0, T);
  const Vec3 d = center_of_gravity(model, s1.q) - center_of_gravity(model, s0.q);
  // The plane's downhill tangent: the horizontal downhill direction d rotated into the plane.
  const Vec3 down = model.ground_frame * Vec3(std::cos(downhill), std::sin(downhill), 0.0);
  Vec3 v = Vec3::Zero();
  for (int i = 0; i < model.n; ++i) v += s1.u.segment<3>(6 * i) / model.n;
  return {d.dot(down), (d - d.dot(down) * down).norm(), v.dot(down)};
}

TEST(Slope, StictionBelowTheFrictionAngle) {
  const Slide s = slide(0.2, 0.9 * std::atan(0.2) / kDeg, 3.0, 1e-14);
  std::printf("creep below atan(mu) over 3 s: %.2e m down, %.2e m across\n", s.down, s.across);
  EXPECT_LT(std::abs(s.down), 1e-10);
  EXPECT_LT(s.across, 1e-10);
}

TEST(Slope, SlidesAboveTheFrictionAngleAtGSinMinusMuCos) {
  const double mu = 0.2, deg = 15.0, T = 1.5, g = 9.81;
  const Slide s = slide(mu, deg, T);
  const double a = g * (std::sin(deg * kDeg) - mu * std::cos(deg * kDeg));
  std::printf("slide %.6f m (exact %.6f m), speed %.6f m/s (exact %.6f), across %.2e m\n", s.down,
              0.5 * a * T * T, s.speed, a * T, s.across);
  EXPECT_NEAR(s.down, 0.5 * a * T * T, 1e-3 * 0.5 * a * T * T);
  EXPECT_NEAR(s.speed, a * T, 1e-3 * a * T);
  EXPECT_LT(s.across, 1e-9);
}

}  // namespace
}  // namespace snake
