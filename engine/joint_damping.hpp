// Implicit joint damping (beyond the paper; ControlParams::implicit_damping): the derivative
// terms of the PD law (61)-(62) taken at the velocity u that leaves the joint stage instead of at
// u_A, so that damping stays stable where the effective inertia is small (K_d dt / Theta > 2
// makes the explicit form overshoot: a link pinned by a contact, or large steps).
//
// Per joint j, besides its four bilateral rows W_J^T u = 0 (40), (42), two soft rows: the
// damping impulses mu_h = tau_h,d dt and mu_v = tau_v,d dt act along the torque directions of
// (52), f_h (link j: +e_y^Bj, link j+1: -R_rel^T e_y) and f_v (link j: +R_rel e_x, link j+1:
// -e_x), whose rates f^T u are the joint rates rate_h, rate_v (engine/control.hpp), and obey
//   mu_h + K_hd dt g_h^T u = 0,  mu_v + K_vd dt g_v^T u = 0,
// a soft constraint of compliance 1 / (K_d dt): g = f for Damping::Joint (then the damping
// matrix is symmetric positive semidefinite and the step only dissipates), and for
// Damping::Body the paper's body rates, g_h = e_y^Bj on link j, g_v = -e_x on link j+1. With
//   u = u_free + M^-1 (W_J lambda + F mu)
// the unknowns (lambda_j, mu_j) solve a block-tridiagonal system of 6x6 blocks (joint j touches
// links j and j+1 only), factored and solved by block Thomas in O(n). The contact impulses of
// the step then act on this damped, joint-consistent free velocity (a splitting: the damping of
// what the contact impulses add comes in the next step).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/controller.hpp"
#include "engine/joint_system.hpp"
#include "engine/kinematics.hpp"
#include "engine/model.hpp"

namespace snake {

class JointDamping {
 public:
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Mat12x6 = Eigen::Matrix<double, 12, 6>;
  using Vec6d = Eigen::Matrix<double, 6, 1>;

  /// Sizes the blocks for a model (outside the time step).
  void resize(const Model& model);

  /// u <- u + M^-1 (W_J lambda + F mu) with W_J^T u = 0 and the soft rows above, at poses P
  /// (n) and with `joints` factored there (its W_J and M^-1). Adds each joint's damping torques
  /// mu / dt [N m] to `torque` (n - 1).
  void apply(const Model& model, double dt, const LinkPose* P, const JointSystem& joints,
             Eigen::VectorXd& u, JointCommand* torque);

 private:
  int nj_ = 0;
  std::vector<Mat12x6> left_, right_;  // rows read (L_j) and force directions (R_j) of joint j
  std::vector<Mat6> lower_, D_inv_, X_;
  std::vector<Vec6d> x_;
};

}  // namespace snake
