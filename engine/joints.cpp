#include "engine/joints.hpp"

#include <algorithm>

namespace snake {

Mat12x4 joint_force_directions(const Model& model, int i, const LinkPose& P_i,
                               const LinkPose& P_next) {
  Mat12x4 W;
  Eigen::Matrix<double, 4, 3> BT_i, BT_next;
  joint_force_directions(model, i, P_i, P_next, W, BT_i, BT_next);
  return W;
}

void joint_force_directions(const Model& model, int i, const LinkPose& P_i, const LinkPose& P_next,
                            Mat12x4& W, Eigen::Matrix<double, 4, 3>& BT_i,
                            Eigen::Matrix<double, 4, 3>& BT_next) {
  joint_constant_directions(W, BT_i, BT_next);
  joint_pose_directions(model, i, P_i, P_next, W, BT_i, BT_next);
}

void joint_constant_directions(Mat12x4& W, Eigen::Matrix<double, 4, 3>& BT_i,
                               Eigen::Matrix<double, 4, 3>& BT_next) {
  double* w = W.data();
  for (int c = 0; c < 3; ++c, w += 12) {
    w[0] = c == 0 ? 1.0 : 0.0;
    w[1] = c == 1 ? 1.0 : 0.0;
    w[2] = c == 2 ? 1.0 : 0.0;
    w[5] = 0.0;
    w[6] = c == 0 ? -1.0 : -0.0;  // -I3, as -Mat3::Identity()
    w[7] = c == 1 ? -1.0 : -0.0;
    w[8] = c == 2 ? -1.0 : -0.0;
    w[11] = 0.0;
    BT_i(c, 2) = 0.0;
    BT_next(c, 2) = 0.0;
  }
  w[0] = w[1] = w[2] = 0.0;
  w[4] = 0.0;
  w[6] = w[7] = w[8] = w[9] = 0.0;
  BT_i(3, 1) = 0.0;
  BT_next(3, 0) = 0.0;
}

namespace {
// joint_gaps as a call, as before it was inline: inlined into this loop GCC fuses its sums
// differently (the gaps differ in the last bits from the projection's, which
// JointProjection.ClosesEveryGapAndKeepsTheCentreOfGravity holds equal).
[[gnu::noinline]] Vec4 joint_gaps_call(const Model& model, int i, const LinkPose& P_i,
                                       const LinkPose& P_next) {
  return joint_gaps(model, i, P_i, P_next);
}
}  // namespace

double max_joint_gap(const Model& model, const LinkPose* poses) {
  double worst = 0.0;
  for (int i = 0; i + 1 < model.n; ++i)
    worst = std::max(worst, joint_gaps_call(model, i, poses[i], poses[i + 1]).head<3>().norm());
  return worst;
}

}  // namespace snake
