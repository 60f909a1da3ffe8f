// The body of apply_friction_law (engine/friction_law.hpp), inline for the two files that call it
// a step per ground contact (engine/friction_law.cpp, engine/force_directions.cpp: the ground's
// 2n contacts, issue 29), not a second interface: everything else calls apply_friction_law.
#pragma once

#include "engine/friction_law.hpp"

namespace snake {

/// The anisotropic laws' frame and scales (Kind::Anisotropic, Kind::Scales), out of line: the
/// isotropic path then needs no saved registers for the call to hypot.
[[gnu::noinline]] void friction_axis_frame(const FrictionLaw& law, double mu, const LinkPose& P,
                                           const SurfaceFrame& f, ContactPoint& c,
                                           ForceDirections& W);

/// FrictionPoint::ContactPoint: C = A - L_SC n, v_C . v = v_A . v - L_SC omega_B . R^T (n x v),
/// so rot_k -= L_SC R^T (n x t_k). Out of line too: its sums are then fused (FMA) the same way for
/// every caller, bit for bit.
[[gnu::noinline]] void friction_contact_point(const LinkPose& P, const SurfaceFrame& f, Vec3& rot_1,
                                              Vec3& rot_2);

/// apply_friction_law with b1 = R^T f.t1, b2 = R^T f.t2 given.
inline void friction_law_directions(const FrictionLaw& law, double mu, FrictionPoint fp,
                                    const LinkPose& P, const SurfaceFrame& f, const Vec3& b1,
                                    const Vec3& b2, ContactPoint& c, ForceDirections& W) {
  const double s = f.s;
  // The velocity of the axis point A = r_G + s e_z is v_G - R r_GA~ omega_B, so a force
  // direction v in I has the rotational part r_GA x (R^T v) = s (-(R^T v)_y, (R^T v)_x, 0)
  // (32), (35); b = R^T v.
  auto lever = [&](const Vec3& b) { return Vec3(-s * b.y(), s * b.x(), 0.0); };
  Vec3 rot_1 = lever(b1), rot_2 = lever(b2);
  if (fp == FrictionPoint::ContactPoint) friction_contact_point(P, f, rot_1, rot_2);
  W.w_T1.head<3>() = f.t1;  // (35)/(36), zeta = t1
  W.w_T1.tail<3>() = rot_1;
  W.w_T2.head<3>() = f.t2;  // zeta = t2
  W.w_T2.tail<3>() = rot_2;
  c.t1 = f.t1;
  c.t2 = f.t2;
  c.mu = mu;
  c.friction_scale = Eigen::Vector2d::Ones();
  switch (law.kind) {
    case FrictionLaw::Kind::Isotropic:
      break;
    case FrictionLaw::Kind::Anisotropic:
    case FrictionLaw::Kind::Scales:
      friction_axis_frame(law, mu, P, f, c, W);
      break;
  }
}

}  // namespace snake
