#include "engine/friction_law.hpp"

#include <Eigen/Geometry>  // cross()
#include <algorithm>
#include <cmath>

#include "engine/friction_law_body.hpp"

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

void friction_axis_frame(const FrictionLaw& law, double mu, const LinkPose& P,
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

void friction_contact_point(const LinkPose& P, const SurfaceFrame& f, Vec3& rot_1, Vec3& rot_2) {
  const Mat3& R = P.R;
  rot_1 -= f.L_SC * (R.transpose() * f.n.cross(f.t1));
  rot_2 -= f.L_SC * (R.transpose() * f.n.cross(f.t2));
}

void apply_friction_law(const FrictionLaw& law, double mu, FrictionPoint fp, const LinkPose& P,
                        const SurfaceFrame& f, ContactPoint& c, ForceDirections& W) {
  apply_friction_law(law, mu, fp, P, f, P.R.transpose() * f.t1, P.R.transpose() * f.t2, c, W);
}

void apply_friction_law(const FrictionLaw& law, double mu, FrictionPoint fp, const LinkPose& P,
                        const SurfaceFrame& f, const Vec3& b1, const Vec3& b2, ContactPoint& c,
                        ForceDirections& W) {
  friction_law_directions(law, mu, fp, P, f, b1, b2, c, W);
}

}  // namespace snake
