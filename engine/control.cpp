#include "engine/control.hpp"

#include <cmath>

#include "engine/gait.hpp"

namespace snake {

namespace {

// The pieces below take R_rel = R^Bi_B(i+1) = R_i^T R_(i+1) (53), which a step computes once
// per joint for the angles, the rates and the torques (52).
JointAngles angles_of(const Mat3& R_rel) {
  JointAngles a;
  a.alpha_h = std::atan2(-R_rel(2, 0), R_rel(0, 0));
  a.alpha_v = std::atan2(-R_rel(1, 2), R_rel(1, 1));
  return a;
}

JointRates rates_of(const Mat3& R_rel, const Vec3& omega_i, const Vec3& omega_next) {
  return JointRates{omega_i(1) - R_rel.row(1).dot(omega_next),
                    R_rel.col(0).dot(omega_i) - omega_next(0)};
}

JointTorques pd_of(const ControlParams& k, const Mat3& R_rel, const Vec3& omega_i,
                   const Vec3& omega_next, const JointCommand& ref, JointAngles* angles = nullptr) {
  const JointAngles a = angles_of(R_rel);
  if (angles != nullptr) *angles = a;
  JointTorques tq;
  if (k.damping == ControlParams::Damping::Joint) {
    const JointRates r = rates_of(R_rel, omega_i, omega_next);
    tq.tau_h = k.K_hp * (a.alpha_h - ref.h) - k.K_hd * r.rate_h;
    tq.tau_v = k.K_vp * (a.alpha_v - ref.v) - k.K_vd * r.rate_v;
  } else {
    tq.tau_h = k.K_hp * (a.alpha_h - ref.h) - k.K_hd * omega_i(1);     // (61)
    tq.tau_v = k.K_vp * (a.alpha_v - ref.v) + k.K_vd * omega_next(0);  // (62)
  }
  return tq;
}

}  // namespace

JointAngles joint_angles(const Mat3& R_i, const Mat3& R_next) {
  const Mat3 R_rel = R_i.transpose() * R_next;  // R^Bi_B(i+1) (53)
  return angles_of(R_rel);
}

JointRates joint_rates(const LinkPose& P_i, const LinkPose& P_next, const Vec3& omega_i,
                       const Vec3& omega_next) {
  const Mat3 R_rel = P_i.R.transpose() * P_next.R;  // R^Bi_B(i+1)
  return rates_of(R_rel, omega_i, omega_next);
}

JointTorques pd_torques(const ControlParams& k, const LinkPose& P_i, const LinkPose& P_next,
                        const Vec3& omega_i, const Vec3& omega_next, const JointCommand& ref,
                        JointAngles* angles) {
  const Mat3 R_rel = P_i.R.transpose() * P_next.R;  // R^Bi_B(i+1)
  return pd_of(k, R_rel, omega_i, omega_next, ref, angles);
}

JointTorques pd_torques(const Model& model, const LinkPose& P_i, const LinkPose& P_next,
                        const Vec3& omega_i, const Vec3& omega_next, int i, double t) {
  const JointReference r = gait_reference(model.gait, model.n - 1, i, t);
  return pd_torques(model.control, P_i, P_next, omega_i, omega_next,
                    JointCommand{r.alpha_h, r.alpha_v});
}

void control_torques(const Model& model, const LinkPose* P, const Eigen::VectorXd& u,
                     Controller::Kind kind, const JointCommand* command, Eigen::VectorXd& tau_C,
                     JointCommand* tau) {
  tau_C.setZero();
  // With implicit damping the step applies the derivative terms at u_E (engine/joint_damping.hpp).
  ControlParams k = model.control;
  if (k.implicit_damping) k.K_hd = k.K_vd = 0.0;
  for (int i = 0; i + 1 < model.n; ++i) {
    const Vec3 w_i = u.segment<3>(6 * i + 3);
    const Vec3 w_next = u.segment<3>(6 * (i + 1) + 3);
    const Mat3 R_rel = P[i].R.transpose() * P[i + 1].R;  // R^Bi_B(i+1)
    JointTorques tq;
    if (kind == Controller::Kind::References) {
      tq = pd_of(k, R_rel, w_i, w_next, command[i]);
    } else {
      tq.tau_h = command[i].h;
      tq.tau_v = command[i].v;
    }
    if (tau != nullptr) tau[i] = JointCommand{tq.tau_h, tq.tau_v};
    // (52) for link i: +[0 tau_h 0] + R^Bi_B(i+1) [tau_v 0 0];
    //      for link i+1: -R^B(i+1)_Bi [0 tau_h 0] - [tau_v 0 0].
    tau_C.segment<3>(6 * i + 3) += Vec3(0.0, tq.tau_h, 0.0) + R_rel * Vec3(tq.tau_v, 0.0, 0.0);
    tau_C.segment<3>(6 * (i + 1) + 3) +=
        -R_rel.transpose() * Vec3(0.0, tq.tau_h, 0.0) - Vec3(tq.tau_v, 0.0, 0.0);
  }
}

}  // namespace snake
