// The parts of a ContactPoint that every obstacle shape shares: given the contact point on the
// link surface and the unit normal from the obstacle to the link, the tangent frame; given the
// axis point, where it sits on the link's axis.
#pragma once

#include "geometry/contact_point.hpp"
#include "geometry/pose.hpp"

namespace snake::geometry {

/// Sets c.point = point, c.normal = normal (unit, obstacle -> link) and the tangents
/// t1 = normalize(e_z^I x normal) (horizontal; e_x^I if the normal is vertical), t2 = normal x t1
/// (= e_z^I for a horizontal normal).
void set_contact_frame(const Vec3& point, const Vec3& normal, ContactPoint& c);

/// Sets c.axis_point = x (a point of the link's axis, in I), c.axis_s = e_z^B . (x - r_G) and
/// c.normal_form = NormalForm::AxisPoint: w_N is the gap's gradient at x.
void set_axis_point(const LinkPose& P, const Vec3& x, ContactPoint& c);

}  // namespace snake::geometry
