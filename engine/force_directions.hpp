// The force directions W of the contacts (section III of the paper): the engine turns a
// contact's geometry (geometry/contact_point.hpp: gap, points, normal, tangents) into the columns
// w of W in link i's velocity coordinates u_i = (v_G in I, omega in B_i), so that the contact's
// velocities are gamma = w^T u_i (gamma = dg/dt for the normal along qdot = F(q) u).
#pragma once

#include <Eigen/Core>

#include "engine/options.hpp"
#include "geometry/contact_point.hpp"
#include "geometry/pose.hpp"

namespace snake {

struct Model;

/// The three columns of W of one contact (one link): w_N and, when mu > 0, w_T1, w_T2.
struct ForceDirections {
  Vec6 w_N = Vec6::Zero();   // normal: gamma_N = w_N^T u_i, (20), (25), (32) [-, m]
  Vec6 w_T1 = Vec6::Zero();  // tangential along ContactPoint::t1, t2: (35)-(36) [-, m]
  Vec6 w_T2 = Vec6::Zero();
};

/// The velocity of the link's material point `point` (in I) along the unit vector `dir` (in I):
///   gamma = dir . (v_G + omega_I x (point - r_G)) = w^T u_i,  w = [dir; R^T ((point - r_G) x
///   dir)].
/// For a fixed convex body and `dir` its unit normal at the nearest points this is also the
/// gradient of the gap (envelope theorem).
Vec6 point_force_direction(const LinkPose& P, const Vec3& point, const Vec3& dir);

/// The same for the axis point r_G + s e_z^B (an end sphere's centre: s = +-L_GS):
///   w = [dir; r_GA x (R^T dir)] = [dir; (-s b_y, s b_x, 0)], b = R^T dir: (32), (35)-(36).
Vec6 axis_force_direction(const LinkPose& P, double s, const Vec3& dir);

/// W of contact c of the link at pose P, as the contact's geometry gives it:
/// - w_N by c.normal_form: at the axis point c.axis_point (AxisPoint), the end sphere's centre
///   (EndSphere: (25), (32)) or the cylinder side's axis point (CylinderSide: (20)-(21));
/// - w_T1, w_T2 of the material contact point c.point along c.t1, c.t2 (35)-(36): an obstacle's
///   own isotropic friction.
ForceDirections contact_directions(const LinkPose& P, const ContactPoint& c);

/// W of the stepper's contacts: contact_directions, except that on the surfaces the snake's skin
/// law acts on (the ground plane and terrain: is_ground_target, is_terrain_target) the friction
/// law of Model::ground_friction (engine/friction_law.hpp) chooses the tangents, scales and W_T:
/// of the velocity of the axis point c.axis_s e_z^B (FrictionPoint::SphereCentre, the paper) or
/// of the touching point (FrictionPoint::ContactPoint). It sets c.t1, c.t2, c.friction_scale
/// (and c.mu = c.mu) for those.
ForceDirections force_directions(const Model& model, FrictionPoint fp, const LinkPose& P,
                                 ContactPoint& c);
/// The same written into W (every column: W's values before do not matter).
void force_directions(const Model& model, FrictionPoint fp, const LinkPose& P, ContactPoint& c,
                      ForceDirections& W);

/// A surface's normal n and tangents t1, t2 (in I) in link i's frame: R^T n, R^T t1, R^T t2, the
/// rotation products that the force directions of the link's contacts with that surface share
/// (the ground plane's two end spheres: one product a link, not a sphere).
struct BodyFrame {
  Vec3 n, t1, t2;
};
BodyFrame body_frame(const LinkPose& P, const Vec3& n, const Vec3& t1, const Vec3& t2);

/// force_directions of a ground sphere contact c (engine/ground.hpp: NormalForm::EndSphere, the
/// plane's frame), given B = body_frame of the plane's frame at P: the same W and c bit for bit.
void ground_force_directions(const Model& model, FrictionPoint fp, const LinkPose& P,
                             const BodyFrame& B, ContactPoint& c, ForceDirections& W);

}  // namespace snake
