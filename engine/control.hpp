// Joint angles and PD joint control (section V-A, section IV-A eqs. 52-54).
#pragma once

#include <Eigen/Core>

#include "engine/controller.hpp"
#include "engine/kinematics.hpp"
#include "engine/model.hpp"

namespace snake {

/// The cardan angles of joint i from R_rel = R_i^T R_(i+1) = R_y(alpha_h) R_x(alpha_v) (eq. 53).
struct JointAngles {
  double alpha_h = 0.0;  // about e_y^Bi: bends the snake in the ground plane [rad]
  double alpha_v = 0.0;  // about e_x^B(i+1): lifts it [rad]
};
JointAngles joint_angles(const Mat3& R_i, const Mat3& R_next);

/// The rates of joint i that its torques (52) do work on (power tau_h rate_h + tau_v rate_v):
/// rate_h = (omega_i)_2 - (R_rel omega_(i+1))_2 = -d alpha_h / dt,
/// rate_v = (R_rel^T omega_i)_1 - (omega_(i+1))_1 = -d alpha_v / dt, R_rel = R_i^T R_(i+1),
/// body rates omega in each link's frame [rad/s].
struct JointRates {
  double rate_h = 0.0;
  double rate_v = 0.0;
};
JointRates joint_rates(const LinkPose& P_i, const LinkPose& P_next, const Vec3& omega_i,
                       const Vec3& omega_next);

/// PD torques of joint i (eqs. 61-62): tau_h = K_hp (alpha_h - alpha_h,r) - K_hd (omega_i)_2,
/// tau_v = K_vp (alpha_v - alpha_v,r) + K_vd (omega_(i+1))_1, with body rates (the paper's form,
/// ControlParams::Damping::Body) and no reference rate; with Damping::Joint the derivative
/// terms are -K_hd rate_h and -K_vd rate_v (joint_rates).
struct JointTorques {
  double tau_h = 0.0;  // [N m]
  double tau_v = 0.0;  // [N m]
};
/// With `angles` non-null it also receives joint_angles(P_i.R, P_next.R), from the same R_rel.
JointTorques pd_torques(const ControlParams& k, const LinkPose& P_i, const LinkPose& P_next,
                        const Vec3& omega_i, const Vec3& omega_next, const JointCommand& ref,
                        JointAngles* angles = nullptr);

/// The same with the references of the model's gait for joint i at time t (any gait type).
/// Not what a plugged-in Controller commands: for the torques a step applied, read
/// StepOutput::joint_torque / StepReport::joint_torque.
JointTorques pd_torques(const Model& model, const LinkPose& P_i, const LinkPose& P_next,
                        const Vec3& omega_i, const Vec3& omega_next, int i, double t);

/// tau_C (eq. 54): size 6n, zero translational slots, body-frame torques tau_Ci (eq. 52)
/// in the rotational slots, at poses `P` (n of them) and velocities u. `command` holds the
/// n - 1 joint commands of a controller of kind `kind`: references for the PD law, or the
/// torques themselves. `tau` (n - 1, may be null) receives the joint torques applied. With
/// ControlParams::implicit_damping the PD law's derivative terms are left out: the joint stage
/// and the contact problem add them at the step's end velocity u_E (engine/joint_damping.hpp,
/// engine/chain_delassus.hpp).
void control_torques(const Model& model, const LinkPose* P, const Eigen::VectorXd& u,
                     Controller::Kind kind, const JointCommand* command, Eigen::VectorXd& tau_C,
                     JointCommand* tau);

}  // namespace snake
