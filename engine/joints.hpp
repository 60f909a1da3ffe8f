// Cardan joints as bilateral constraints (section III-C).
// Joint i (0-based, i = 0..n-2) joins the front of link i to the rear of link i+1:
//   g_J_chi = e_chi . (r_Gi + L_i/2 e_z^Bi - r_G(i+1) + L_(i+1)/2 e_z^B(i+1)),  chi = x, y, z
//   g_J_phi = e_y^Bi . e_x^B(i+1)   (no relative twist)
// and gamma_J = W_Ji^T [u_i; u_(i+1)] with W_Ji = [w_Jx w_Jy w_Jz w_Jphi] (eqs. 39-42).
#pragma once

#include <Eigen/Core>

#include "engine/kinematics.hpp"
#include "engine/model.hpp"

namespace snake {

using Mat12x4 = Eigen::Matrix<double, 12, 4>;

/// (g_Jx, g_Jy, g_Jz, g_Jphi) of joint i [m, m, m, -]. Inline, as joint_pose_directions: the
/// joint projection and the factor call them for every joint (issue 29: the calls cost more than
/// a tenth of them).
inline Vec4 joint_gaps(const Model& model, int i, const LinkPose& P_i, const LinkPose& P_next) {
  const double h = 0.5 * model.body(i).L, h_next = 0.5 * model.body(i + 1).L;
  Vec4 g;
  g.head<3>() = P_i.r_G + h * P_i.e_z - P_next.r_G + h_next * P_next.e_z;
  g(3) = P_i.R.col(1).dot(P_next.R.col(0));
  return g;
}
/// W_Ji, 12x4 (eqs. 40, 42): rows 0-5 act on u_i, rows 6-11 on u_(i+1).
Mat12x4 joint_force_directions(const Model& model, int i, const LinkPose& P_i,
                               const LinkPose& P_next);
/// The same written into W, and the transposes of its rotational rows (rows 3-5 into BT_i,
/// rows 9-11 into BT_next, 4x3 each) written from the same values: the joint system's factor
/// (engine/joint_system.hpp) reads both, and reading W back to transpose it stalled the chain.
void joint_force_directions(const Model& model, int i, const LinkPose& P_i, const LinkPose& P_next,
                            Mat12x4& W, Eigen::Matrix<double, 4, 3>& BT_i,
                            Eigen::Matrix<double, 4, 3>& BT_next);
/// The two halves of that: the entries that do not depend on the poses (the +-I3 translational
/// rows and the zeros, for any joint) and the others. A W and B^T that hold the constant part
/// need only the pose part at a new configuration (JointSystem: once at resize, twice a step).
void joint_constant_directions(Mat12x4& W, Eigen::Matrix<double, 4, 3>& BT_i,
                               Eigen::Matrix<double, 4, 3>& BT_next);
inline void joint_pose_directions(const Model& model, int i, const LinkPose& P_i,
                                  const LinkPose& P_next, Mat12x4& W,
                                  Eigen::Matrix<double, 4, 3>& BT_i,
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

/// Largest translational joint gap |(g_Jx, g_Jy, g_Jz)| over all joints [m].
double max_joint_gap(const Model& model, const LinkPose* poses);

}  // namespace snake
