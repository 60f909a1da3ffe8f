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

/// (g_Jx, g_Jy, g_Jz, g_Jphi) of joint i [m, m, m, -].
Vec4 joint_gaps(const Model& model, int i, const LinkPose& P_i, const LinkPose& P_next);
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
void joint_pose_directions(const Model& model, int i, const LinkPose& P_i, const LinkPose& P_next,
                           Mat12x4& W, Eigen::Matrix<double, 4, 3>& BT_i,
                           Eigen::Matrix<double, 4, 3>& BT_next);

/// Largest translational joint gap |(g_Jx, g_Jy, g_Jz)| over all joints [m].
double max_joint_gap(const Model& model, const LinkPose* poses);

}  // namespace snake
