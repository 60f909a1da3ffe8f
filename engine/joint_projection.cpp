// The end point's joint projection (stage 7 of engine/stepper.hpp): q_E back onto g_J = 0.
#include <algorithm>
#include <cmath>

#include "engine/joints.hpp"
#include "engine/kinematics.hpp"
#include "engine/link_motion.hpp"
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

// Per iteration, link k's displacement (M^-1 W_J lambda)_k (JointSystem::link_impulse) is applied
// in one sweep (issue 29), without the zeroed 6n displacement vector of add_impulse and displace:
// the same sums in the same order (same bytes). The poses stay link_poses' own loop: inlined here
// (with the gaps in the same sweep) GCC contracts the products differently and the last bits
// change.
double project_joints(const Model& model, int iterations, Eigen::VectorXd& q,
                      std::vector<LinkPose>& P_E, StepScratch& s) {
  const int n = model.n;
  const int nj = std::max(n - 1, 0);
  // Local pointers: Eigen's packet stores may alias anything, so the vectors' data pointers
  // would be reloaded after every store.
  double* qd = q.data();
  LinkPose* P = P_E.data();
  double* b = s.joint_rhs.data();
  // g_J of joint i at P, negated into joint_rhs; returns |(g_Jx, g_Jy, g_Jz)|^2 (the largest
  // norm is the root of the largest square: the square root is monotonic and correctly rounded).
  auto gap = [&](int i) {
    const Vec4 g = joint_gaps(model, i, P[i], P[i + 1]);
    Eigen::Map<Vec4>(b + 4 * i) = -g;
    return g.head<3>().squaredNorm();
  };
  auto gaps = [&]() {
    double worst2 = 0.0;
    for (int i = 0; i < nj; ++i) worst2 = std::max(worst2, gap(i));
    return std::sqrt(worst2);
  };
  link_poses(model, q, P);
  double worst = gaps();
  // Gauss-Newton with the factor of A at the first iterate only: the displacements are tiny
  // (the gap after a step is 1e-8 to 3e-5 m), so a later iteration converges at a rate of that
  // order without refactoring.
  for (int it = 0; it < iterations && nj > 0; ++it) {
    if (worst < kJointGapTol) break;
    if (it == 0) s.joints.factor(model, P);
    s.joints.solve(s.joint_rhs);  // lambda = A^-1 (-g_J), in b
    for (int k = 0; k < n; ++k) displace_link(qd + 7 * k, s.joints.link_impulse(k, b).data());
    link_poses(model, q, P);
    worst = gaps();
  }
  return worst;
}

}  // namespace snake
