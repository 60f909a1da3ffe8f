// The snake's friction law on every surface it lies on (beyond the paper's isotropic mu_T): the
// one seam that turns a surface's normal and tangent plane, the link's axis and the friction
// point into a ContactPoint's tangents t1, t2, mu and friction_scale and its force directions
// w_T1, w_T2 (35)-(36). Used by the ground plane (flat: n = e_z; inclined: Model::ground_frame, one
// code path, engine/ground.cpp) and by every terrain piece (heightfields, meshes, boxes; the
// stepper applies it to the detector's terrain contacts). Obstacles keep their own isotropic
// friction (ObstacleShape::friction) and never see it.
//
// Extending the law (e.g. a forward/backward "scales" law): add a Kind and its coefficients to
// FrictionLaw, say what max_mu() is for it, and set its tangents and scales in
// apply_friction_law; every surface then gets it. A surface's own coefficient (a terrain piece's
// `friction`) replaces the law's largest coefficient mu and keeps the law's shape: the scales
// mu_k / max_mu() stay (for the isotropic law: mu_T is replaced).
#pragma once

#include <Eigen/Core>

#include "engine/force_directions.hpp"
#include "engine/options.hpp"
#include "geometry/contact_point.hpp"
#include "geometry/pose.hpp"

namespace snake {

/// The ground friction law of the snake's skin (Model::ground_friction).
struct FrictionLaw {
  enum class Kind {
    Isotropic,    // Coulomb's disk of radius mu_T lambda_N (the paper, (58))
    Anisotropic,  // the ellipse of semi-axes mu_along lambda_N along the link's axis projected
                  // on the surface and mu_across lambda_N across it, maximum dissipation
    Scales,       // the union of two half-ellipses (Hu et al., PNAS 2009): semi-axes mu_along
                  // lambda_N resisting sliding forward (toward the head, link n's end),
                  // mu_backward lambda_N resisting sliding backward, mu_across lambda_N across;
                  // maximum dissipation (prox_scales, engine/prox.hpp)
  };
  Kind kind = Kind::Isotropic;
  double mu_T = 0.05;         // isotropic coefficient [-]
  double mu_along = 0.05;     // anisotropic, along the axis [-]
  double mu_across = 0.05;    // anisotropic, across the axis [-]
  double mu_backward = 0.05;  // scales: along the axis, sliding backward (mu_along: forward) [-]

  /// The ellipse or the scales: a law with the axis frame and friction_scale.
  bool anisotropic() const { return kind == Kind::Anisotropic || kind == Kind::Scales; }
  bool scales() const { return kind == Kind::Scales; }
  /// The law's largest coefficient: ContactPoint::mu of a ground contact, the default
  /// `friction` of a terrain piece (so that a piece without one is the ground's law) [-].
  double max_mu() const;
};

/// Where a link touches a surface, as the friction law needs it.
struct SurfaceFrame {
  Vec3 n = Vec3::UnitZ();   // unit normal of the surface, towards the link
  Vec3 t1 = Vec3::UnitX();  // unit tangents, t1 x t2 = n: the isotropic law's directions
  Vec3 t2 = Vec3::UnitY();
  // The axis point of the contact, s e_z^B from the link's centre r_G (the end spheres' centres
  // s = -+L_GS; a cylinder-side contact's axis point anywhere between) [m].
  double s = 0.0;
  double L_SC = 0.0;  // capsule radius: the touching point is the axis point - L_SC n [m]
};

/// Sets c.t1, c.t2, c.mu, c.friction_scale and W.w_T1, W.w_T2 of the contact of link pose P with
/// a surface of coefficient `mu` (the law's max_mu() for the ground plane, a piece's friction):
/// - W_T: (35)-(36) with e_x^I, e_y^I replaced by the tangents, of the velocity of the axis
///   point (FrictionPoint::SphereCentre, the paper) or of the touching point axis point -
///   L_SC n (ContactPoint: adds -L_SC R^T (n x t) to the rotational part);
/// - isotropic: t1, t2 = f.t1, f.t2, friction_scale (1, 1);
/// - anisotropic: t1 along the link's axis projected on the tangent plane, t2 = n x t1 (f.t1,
///   f.t2 when the axis is along n), friction_scale = (mu_along, mu_across) / max_mu();
/// - scales: as anisotropic (t1 toward the head), and friction_scale_backward = mu_backward /
///   max_mu().
/// c.mu = mu. With n = e_z, t1 = e_x, t2 = e_y the arithmetic is the paper's closed form.
void apply_friction_law(const FrictionLaw& law, double mu, FrictionPoint fp, const LinkPose& P,
                        const SurfaceFrame& f, ContactPoint& c, ForceDirections& W);
/// The same with b1 = R^T f.t1, b2 = R^T f.t2 given (body_frame, engine/force_directions.hpp).
void apply_friction_law(const FrictionLaw& law, double mu, FrictionPoint fp, const LinkPose& P,
                        const SurfaceFrame& f, const Vec3& b1, const Vec3& b2, ContactPoint& c,
                        ForceDirections& W);

}  // namespace snake
