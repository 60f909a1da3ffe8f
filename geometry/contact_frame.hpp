// The parts of a ContactPoint that every obstacle shape shares: given the contact point on the
// link surface and the unit normal from the obstacle to the link, the tangent frame and the force
// directions of the material contact point's velocity.
#pragma once

#include "geometry/contact_point.hpp"
#include "geometry/pose.hpp"

namespace snake::geometry {

/// Force direction of the velocity of the link's material point `point` (in I) along the unit
/// vector `dir` (in I), for u_i = (v_G in I, omega in B_i):
///   gamma = dir . (v_G + omega_I x (point - r_G)) = w^T u_i,
///   w = [dir; R^T ((point - r_G) x dir)].
/// For a fixed convex obstacle and `dir` the unit normal at the nearest points this is also the
/// gradient of the gap (envelope theorem), which is why every shape builds w_N from it.
Vec6 point_force_direction(const LinkPose& P, const Vec3& point, const Vec3& dir);

/// Sets c.point = point, c.normal = normal (unit, obstacle -> link), the tangents
/// t1 = normalize(e_z^I x normal) (horizontal; e_x^I if the normal is vertical), t2 = normal x t1
/// (= e_z^I for a horizontal normal) and w_T1, w_T2 = point_force_direction(P, point, t1 / t2).
/// w_N is left to the caller (the cylinder uses the paper's eqs. (20), (25)).
void set_contact_frame(const LinkPose& P, const Vec3& point, const Vec3& normal, ContactPoint& c);

}  // namespace snake::geometry
