// The stepper's contact stage (engine/stepper.cpp, stage 4): which ground spheres enter the
// active set, with which force directions, and which stay candidates for the re-checks after
// the solve.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "engine/force_directions.hpp"
#include "engine/ground.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "tests/support/scenes.hpp"

namespace snake {
namespace {

// A straight snake at rest on the ground, pitched by 0.05 rad about its lowest sphere centre:
// the spheres near it touch, the others are up to ~0.15 m above the ground.
State pitched_snake(const Model& model) {
  State s = initial_state(model, StartParams{});
  Vec3 pivot = Vec3::Constant(1e300);
  for (int i = 0; i < model.n; ++i)
    for (bool front : {true, false}) {
      const ContactPoint c = ground_contact(model, link_pose(s.q, i), i, front);
      if (c.axis_point.x() < pivot.x()) pivot = c.axis_point;
    }
  const Eigen::Quaterniond q_y(Eigen::AngleAxisd(-0.05, Vec3::UnitY()));
  for (int i = 0; i < model.n; ++i) {
    s.q.segment<3>(7 * i) = pivot + q_y * (Vec3(s.q.segment<3>(7 * i)) - pivot);
    const Vec4 p = s.q.segment<4>(7 * i + 3);
    const Eigen::Quaterniond r = q_y * Eigen::Quaterniond(p(0), p(1), p(2), p(3));
    s.q.segment<4>(7 * i + 3) = Vec4(r.w(), r.x(), r.y(), r.z());
  }
  return s;
}

// Every sphere is a candidate (predictive contacts): those that activate at stage 4 are in the
// active set in link order, front sphere first, with force_directions' W of ground_contact at
// q_M bit for bit; the others are in ground_candidates in the same order, and each of them is
// farther than the predictive activation's reach (issue 29 builds the active ones in place).
TEST(StepperStages, GroundSpheresSplitIntoActiveAndCandidates) {
  const Model model = scenes::straight_snake(0.3);
  StepOptions opt;
  ASSERT_TRUE(opt.predictive_contacts);
  const State s0 = pitched_snake(model);
  State s = s0;
  Workspace ws(model);
  StepReport rep;
  step(model, opt, opt.dt, nullptr, s, ws, rep);
  ASSERT_TRUE(rep.converged);
  const StepOutput& out = ws.out;
  const StepScratch& sc = ws.scratch;
  std::size_t a = 0, c = 0;
  int n_active = 0;
  for (int i = 0; i < model.n; ++i)
    for (bool front : {true, false}) {
      const LinkPose& P = out.P_M[static_cast<std::size_t>(i)];
      ContactPoint cp = ground_contact(model, P, i, front);
      const ForceDirections W = force_directions(model, opt.friction_point, P, cp);
      const bool in_active =
          a < out.active.size() && out.active[a].link == i && out.active[a].target == cp.target;
      const bool in_candidates = c < sc.ground_candidates.size() &&
                                 sc.ground_candidates[c].link == i &&
                                 sc.ground_candidates[c].target == cp.target;
      ASSERT_NE(in_active, in_candidates) << "link " << i << " front " << front;
      const ContactPoint& got = in_active ? out.active[a] : sc.ground_candidates[c];
      const ForceDirections& got_W = in_active ? out.W[a] : sc.ground_W[c];
      EXPECT_EQ(got.g, cp.g);
      EXPECT_EQ(got.point, cp.point);
      EXPECT_EQ(got_W.w_N, W.w_N);
      EXPECT_EQ(got_W.w_T1, W.w_T1);
      EXPECT_EQ(got_W.w_T2, W.w_T2);
      if (in_active) {
        ++a;
        ++n_active;
      } else {
        ++c;
        // Not even the free motion (at most g dt down over a step from rest) brings it near.
        EXPECT_GT(cp.g, 1e-4) << "link " << i;
      }
    }
  EXPECT_EQ(c, sc.ground_candidates.size());
  EXPECT_GE(n_active, 1);
  EXPECT_GE(c, 15u);
  // Whatever the re-checks added comes after the stage-4 contacts, from the candidates.
  for (; a < out.active.size(); ++a)
    EXPECT_TRUE(std::any_of(
        sc.ground_candidates.begin(), sc.ground_candidates.end(), [&](const ContactPoint& g) {
          return g.link == out.active[a].link && g.target == out.active[a].target;
        }));
}

}  // namespace
}  // namespace snake
