#include "engine/joints.hpp"

#include <algorithm>

namespace snake {

Vec4 joint_gaps(const Model& model, int i, const LinkPose& P_i, const LinkPose& P_next) {
  const double h = 0.5 * model.body(i).L, h_next = 0.5 * model.body(i + 1).L;
  Vec4 g;
  g.head<3>() = P_i.r_G + h * P_i.e_z - P_next.r_G + h_next * P_next.e_z;
  g(3) = P_i.R.col(1).dot(P_next.R.col(0));
  return g;
}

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

void joint_pose_directions(const Model& model, int i, const LinkPose& P_i, const LinkPose& P_next,
                           Mat12x4& W, Eigen::Matrix<double, 4, 3>& BT_i,
                           Eigen::Matrix<double, 4, 3>& BT_next) {
  const double h = 0.5 * model.body(i).L, h_next = 0.5 * model.body(i + 1).L;
  // d/dt (R a_B) = -R a~ omega_B, so the rotational rows of (40) are
  //   (-h R_i e_z~)^T e_chi = h e_z x (R_i^T e_chi) = h (-R_i(chi,1), R_i(chi,0), 0),
  // and +h_next (..) for link i+1 (its end point is r_G - h_next e_z, the opposite sign of g_J).
  // (42): d/dt (e_y^Bi . e_x^B(i+1)) = -(R_i e_y~ w_i).e_x^(i+1) - (R_(i+1) e_x~ w_(i+1)).e_y^i,
  // so the rows are e_y x (R_i^T e_x^(i+1)) and e_x x (R_(i+1)^T e_y^i).
  const Vec3 a = P_i.R.transpose() * P_next.R.col(0);
  const Vec3 b = P_next.R.transpose() * P_i.R.col(1);
  // Column by column (W is column-major 12x4), and B^T of each side (4x3) from the same values:
  // column k of B^T is rotational row 3 + k (9 + k) of W.
  double* w = W.data();
  for (int c = 0; c < 3; ++c, w += 12) {
    const double f0 = -h * P_i.R(c, 1), f1 = h * P_i.R(c, 0);
    const double r0 = -h_next * P_next.R(c, 1), r1 = h_next * P_next.R(c, 0);
    w[3] = f0;
    w[4] = f1;
    w[9] = r0;
    w[10] = r1;
    BT_i(c, 0) = f0;
    BT_i(c, 1) = f1;
    BT_next(c, 0) = r0;
    BT_next(c, 1) = r1;
  }
  w[3] = a.z();
  w[5] = -a.x();
  w[10] = -b.z();
  w[11] = b.y();
  BT_i(3, 0) = a.z();
  BT_i(3, 2) = -a.x();
  BT_next(3, 1) = -b.z();
  BT_next(3, 2) = b.y();
}

double max_joint_gap(const Model& model, const LinkPose* poses) {
  double worst = 0.0;
  for (int i = 0; i + 1 < model.n; ++i)
    worst = std::max(worst, joint_gaps(model, i, poses[i], poses[i + 1]).head<3>().norm());
  return worst;
}

}  // namespace snake
