// The end point's joint projection (stage 7 of engine/stepper.hpp): q_E back onto g_J = 0.
#include <algorithm>

#include "engine/joints.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"

namespace snake {

namespace {
// The projection stops once every translational joint gap is below this (issue 29's floor) [m].
// Measured on the asset scenes (3 s each): the gap before it is 1e-9 to 3e-5 m (none below
// 1e-12, so it cannot be skipped), one Gauss-Newton iteration leaves at most 1.8e-9 m
// (quadratic: ~gap^2 / m) and is enough on 84 % of the paper scene's steps (1.16 iterations a
// step; the former stop at 1e-14 m took 1.69), two leave at most 2e-13 m.
constexpr double kJointGapTol = 1e-12;
}  // namespace

double project_joints(const Model& model, int iterations, Eigen::VectorXd& q,
                      std::vector<LinkPose>& P_E, StepScratch& s) {
  const int nj = std::max(model.n - 1, 0);
  // g_J at P_E, negated into joint_rhs; returns the largest translational gap (max_joint_gap).
  auto gaps = [&]() {
    double worst = 0.0;
    for (int i = 0; i < nj; ++i) {
      const Vec4 g = joint_gaps(model, i, P_E[i], P_E[i + 1]);
      s.joint_rhs.segment<4>(4 * i) = -g;
      worst = std::max(worst, g.head<3>().norm());
    }
    return worst;
  };
  link_poses(model, q, P_E.data());
  double worst = gaps();
  // Gauss-Newton with the factor of A at the first iterate only: the displacements are tiny
  // (the gap after a step is 1e-8 to 3e-5 m), so a later iteration converges at a rate of that
  // order without refactoring.
  for (int it = 0; it < iterations && nj > 0; ++it) {
    if (worst < kJointGapTol) break;
    if (it == 0) s.joints.factor(model, P_E.data());
    s.joints.solve(s.joint_rhs);  // lambda = A^-1 (-g_J)
    s.delta.setZero();
    s.joints.add_impulse(s.joint_rhs, s.delta);  // M^-1 W_J lambda
    displace(model, q, s.delta);
    link_poses(model, q, P_E.data());
    worst = gaps();
  }
  return worst;
}

}  // namespace snake
