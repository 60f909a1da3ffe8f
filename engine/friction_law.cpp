#include "engine/friction_law.hpp"

#include <Eigen/Geometry>  // cross()
#include <algorithm>
#include <cmath>

namespace snake {

double FrictionLaw::max_mu() const {
  switch (kind) {
    case Kind::Anisotropic:
      return std::max(mu_along, mu_across);
    case Kind::Scales:
      return std::max({mu_along, mu_backward, mu_across});
    case Kind::Isotropic:
      break;
  }
  return mu_T;
}

namespace {

// The anisotropic laws' frame and scales (apply_friction_law), out of line: the isotropic path
// then needs no saved registers for the call to hypot (issue 29: the ground's 2n calls a step).
[[gnu::noinline]] void axis_frame(const FrictionLaw& law, double mu, const LinkPose& P,
                                  const SurfaceFrame& f, ContactPoint& c, ForceDirections& W) {
  // The tangent frame along and across the link's axis projected on the surface; the force
  // directions are linear in the tangent, so w_T(t) = t_1 w_T1 + t_2 w_T2.
  const double ax = f.t1.dot(P.e_z), ay = f.t2.dot(P.e_z), len = std::hypot(ax, ay);
  if (len > 1e-12) {
    const double cx = ax / len, cy = ay / len;  // along; across = n x along
    const Vec6 w_1 = W.w_T1, w_2 = W.w_T2;
    W.w_T1 = cx * w_1 + cy * w_2;
    W.w_T2 = -cy * w_1 + cx * w_2;
    c.t1 = cx * f.t1 + cy * f.t2;
    c.t2 = -cy * f.t1 + cx * f.t2;
  }  // the axis along n: no axis in the plane, t1 and t2 (a measure-zero case)
  const double top = law.max_mu();
  if (mu > 0.0 && top > 0.0)
    c.friction_scale = Eigen::Vector2d(law.mu_along / top, law.mu_across / top);
  // Scales: t1 is e_z^B projected, toward the head: a force along -t1 resists forward
  // sliding (mu_along), along +t1 backward sliding (mu_backward).
  if (law.scales() && mu > 0.0 && top > 0.0) c.friction_scale_backward = law.mu_backward / top;
}

}  // namespace

void apply_friction_law(const FrictionLaw& law, double mu, FrictionPoint fp, const LinkPose& P,
                        const SurfaceFrame& f, ContactPoint& c, ForceDirections& W) {
  apply_friction_law(law, mu, fp, P, f, P.R.transpose() * f.t1, P.R.transpose() * f.t2, c, W);
}

void apply_friction_law(const FrictionLaw& law, double mu, FrictionPoint fp, const LinkPose& P,
                        const SurfaceFrame& f, const Vec3& b1, const Vec3& b2, ContactPoint& c,
                        ForceDirections& W) {
  const Mat3& R = P.R;
  const double s = f.s;
  // The velocity of the axis point A = r_G + s e_z is v_G - R r_GA~ omega_B, so a force
  // direction v in I has the rotational part r_GA x (R^T v) = s (-(R^T v)_y, (R^T v)_x, 0)
  // (32), (35); b = R^T v.
  auto lever = [&](const Vec3& b) { return Vec3(-s * b.y(), s * b.x(), 0.0); };
  Vec3 rot_1 = lever(b1), rot_2 = lever(b2);
  if (fp == FrictionPoint::ContactPoint) {
    // C = A - L_SC n: v_C . v = v_A . v - L_SC omega_B . R^T (n x v).
    rot_1 -= f.L_SC * (R.transpose() * f.n.cross(f.t1));
    rot_2 -= f.L_SC * (R.transpose() * f.n.cross(f.t2));
  }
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
      axis_frame(law, mu, P, f, c, W);
      break;
  }
}

}  // namespace snake
