// Implicit joint damping (beyond the paper; ControlParams::implicit_damping): the derivative
// terms of the PD law (61)-(62) taken at the step's end velocity u_E instead of at u_A, so that
// damping stays stable where the effective inertia is small (K_d dt / Theta > 2 makes the
// explicit form overshoot: a link pinned by a contact, or large steps).
//
// Per joint j, besides its four bilateral rows W_J^T u = 0 (40), (42), two soft rows: the
// damping impulses mu_h = tau_h,d dt and mu_v = tau_v,d dt act along the torque directions of
// (52), f_h (link j: +e_y^Bj, link j+1: -R_rel^T e_y) and f_v (link j: +R_rel e_x, link j+1:
// -e_x), whose rates f^T u are the joint rates rate_h, rate_v (engine/control.hpp), and obey
//   mu_h + K_hd dt g_h^T u_E = 0,  mu_v + K_vd dt g_v^T u_E = 0,
// a soft constraint of compliance 1 / (K_d dt): g = f for Damping::Joint (then the damping
// matrix is symmetric positive semidefinite and the step only dissipates), and for
// Damping::Body the paper's body rates, g_h = e_y^Bj on link j, g_v = -e_x on link j+1.
// Joint j's six rows: read by L_j (12x6: W_J, K_hd dt g_h, K_vd dt g_v), acting along R_j (12x6:
// W_J, f_h, f_v), rows 0-5 link j, 6-11 link j+1. With u = v + M^-1 R x the rows ask
//   L^T u + C x = 0,  C = diag(0, 0, 0, 0, 1, 1) per joint,
// a block-tridiagonal system (L^T M^-1 R + C) x = -L^T v of 6x6 blocks (joint j touches links j
// and j+1 only), factored and solved by block Thomas in O(n). The joint stage applies it to the
// free velocity (u_free,J); the chain solver (engine/chain_delassus.hpp) applies it to what the
// contact impulses add, with each link's contact response in place of M^-1 in its Newton
// system, so that u_E = u_free,J + M_D^-1 W Lambda meets the soft rows with the contacts'
// impulses included (M_D^-1: the inverse mass on velocities that keep the joints closed and the
// damping law, the damped counterpart of M_J^-1).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/block_thomas.hpp"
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

  /// The rows L_j, R_j at poses P (n) and the factor of L^T M^-1 R + C, with `joints` factored
  /// there (its W_J and M^-1; kept by pointer until the next factor).
  void factor(const Model& model, double dt, const LinkPose* P, const JointSystem& joints);

  /// v <- v + M^-1 R x with x = -(L^T M^-1 R + C)^-1 L^T v (6 nj): after it L^T v + C x = 0,
  /// the joints closed and the damping law met. x's entries 6 j + 4, 6 j + 5 are joint j's
  /// damping impulses mu_h, mu_v [N m s].
  void remove_violation(Eigen::VectorXd& v, Eigen::VectorXd& x) const;

  /// The joint stage: factor, then remove_violation on u, and each joint's damping torques
  /// mu / dt [N m] added to `torque` (n - 1; may be null).
  void apply(const Model& model, double dt, const LinkPose* P, const JointSystem& joints,
             Eigen::VectorXd& u, JointCommand* torque);

  /// torque[j] += (mu_h, mu_v) / dt of the impulses x (6 nj) [N m].
  void add_torques(const Eigen::VectorXd& x, double dt, JointCommand* torque) const;

  // For the chain solver's Newton system (engine/chain_delassus.cpp).
  int joint_count() const { return nj_; }
  /// Factors L^T S R + C into `thomas` for link responses S (n 6x6 blocks, u_i = S_i f_i).
  void factor_system(const Mat6* S, BlockThomas6& thomas) const;
  /// L_j^T u, the six rows of joint j at the velocities of links j and j+1.
  Vec6d rows_times(int j, const Vec6& u_front, const Vec6& u_rear) const {
    return left_[j].topRows<6>().transpose() * u_front +
           left_[j].bottomRows<6>().transpose() * u_rear;
  }
  /// The force joint j's impulses x_j put on link j (R_j's rows 0-5) and on link j+1 (6-11).
  Vec6 force_front(int j, const Vec6d& x_j) const { return right_[j].topRows<6>() * x_j; }
  Vec6 force_rear(int j, const Vec6d& x_j) const { return right_[j].bottomRows<6>() * x_j; }

 private:
  int nj_ = 0;
  const JointSystem* joints_ = nullptr;
  std::vector<Mat12x6> left_, right_;  // L_j and R_j
  std::vector<Mat6> Minv_;             // M_i^-1 as 6x6 blocks (factor's link responses)
  BlockThomas6 thomas_;                // the factor of L^T M^-1 R + C
  Eigen::VectorXd x_;                  // apply()'s impulses
};

}  // namespace snake
