#include "engine/joints.hpp"

#include <algorithm>

namespace snake {

Vec4 joint_gaps(const Model& model, const LinkPose& P_i, const LinkPose& P_next) {
  const double h = 0.5 * model.L;
  Vec4 g;
  g.head<3>() = P_i.r_G + h * P_i.e_z - P_next.r_G + h * P_next.e_z;
  g(3) = P_i.R.col(1).dot(P_next.R.col(0));
  return g;
}

Mat12x4 joint_force_directions(const Model& model, const LinkPose& P_i, const LinkPose& P_next) {
  const double h = 0.5 * model.L;
  const Mat3 ez_skew = skew(Vec3::UnitZ());
  // d/dt (R a_B) = -R a~ omega_B: the rotational rows of (40) are -(e_chi^T L/2 R e_z~)^T.
  const Mat3 A_i = -h * P_i.R * ez_skew;        // d(L/2 e_z^Bi)/d omega_i
  const Mat3 A_next = -h * P_next.R * ez_skew;  // d(L/2 e_z^B(i+1))/d omega_(i+1)
  Mat12x4 W = Mat12x4::Zero();
  for (int chi = 0; chi < 3; ++chi) {
    const Vec3 e = Vec3::Unit(chi);
    W.block<3, 1>(0, chi) = e;
    W.block<3, 1>(3, chi) = A_i.transpose() * e;
    W.block<3, 1>(6, chi) = -e;
    W.block<3, 1>(9, chi) = A_next.transpose() * e;
  }
  // (42): d/dt (e_y^Bi . e_x^B(i+1)) = -(R_i e_y~ w_i).e_x^(i+1) - (R_(i+1) e_x~ w_(i+1)).e_y^i
  const Vec3 ey_i = P_i.R.col(1);
  const Vec3 ex_next = P_next.R.col(0);
  W.block<3, 1>(3, 3) = -(P_i.R * skew(Vec3::UnitY())).transpose() * ex_next;
  W.block<3, 1>(9, 3) = -(P_next.R * skew(Vec3::UnitX())).transpose() * ey_i;
  return W;
}

double max_joint_gap(const Model& model, const LinkPose* poses) {
  double worst = 0.0;
  for (int i = 0; i + 1 < model.n; ++i)
    worst = std::max(worst, joint_gaps(model, poses[i], poses[i + 1]).head<3>().norm());
  return worst;
}

}  // namespace snake
