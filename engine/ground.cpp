#include "engine/ground.hpp"

namespace snake {

double ground_gap(const Model& model, const LinkPose& P, bool front) {
  const double s = front ? model.L_GS : -model.L_GS;
  return P.r_G.z() + s * P.e_z.z() - model.L_SC;  // (13)
}

ContactPoint ground_contact(const Model& model, FrictionPoint fp, const LinkPose& P, int link,
                            bool front) {
  ContactPoint c;
  c.link = link;
  c.target = front ? kGroundFront : kGroundRear;
  const Vec3 r_GS_B(0.0, 0.0, front ? model.L_GS : -model.L_GS);  // r_GiSQi in B_i
  c.g = ground_gap(model, P, front);
  c.mu = model.mu_T;
  // -R r_GS~ maps omega_B to the velocity of S relative to G, in I.
  const Mat3 J_S = -P.R * skew(r_GS_B);
  Mat3 J_T = J_S;  // velocity map of the point whose slip the friction opposes
  if (fp == FrictionPoint::ContactPoint) {
    // Touching point C = S - L_SC e_z^I: v_C = v_S + omega_I x (-L_SC e_z^I), omega_I = R omega_B.
    J_T += -model.L_SC * (-skew(Vec3::UnitZ())) * P.R;  // omega x a = -a~ omega
  }
  c.w_N << Vec3::UnitZ(), J_S.transpose() * Vec3::UnitZ();   // (32)
  c.w_T1 << Vec3::UnitX(), J_T.transpose() * Vec3::UnitX();  // (35)/(36), zeta = x
  c.w_T2 << Vec3::UnitY(), J_T.transpose() * Vec3::UnitY();  // zeta = y
  c.point = P.r_G + P.R * r_GS_B - model.L_SC * Vec3::UnitZ();
  c.normal = Vec3::UnitZ();
  c.t1 = Vec3::UnitX();
  c.t2 = Vec3::UnitY();
  return c;
}

}  // namespace snake
