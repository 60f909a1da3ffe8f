// Ground contact of the end spheres (sections II-C, III-B): the gaps g_N (13), the normal force
// directions w_N (32) and the tangential ones w_T (35)-(36).
#pragma once

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/model.hpp"
#include "engine/options.hpp"

namespace snake {

/// g_N of the front (front = true) or rear sphere of link `link` (0-based): z(S) - L_SC (eq. 13),
/// or on an inclined ground n . S - L_SC [m].
double ground_gap(const Model& model, const LinkPose& P, int link, bool front);

/// The ground contact of one end sphere of link `link`: g_N (13), w_N (32), w_T (35)-(36) along
/// e_x^I and e_y^I (the inclined plane: along its normal and tangents, Model::ground_frame), mu =
/// mu_T. With FrictionPoint::ContactPoint the tangential directions take the velocity of the
/// touching point S - L_SC e_z^I instead of the sphere centre. With Model::anisotropic the tangents
/// are along and across the link's axis projected on the ground, mu is the larger of mu_along,
/// mu_across and friction_scale the ellipse's axes.
ContactPoint ground_contact(const Model& model, FrictionPoint fp, const LinkPose& P, int link,
                            bool front);

}  // namespace snake
