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

/// The ground contact of one end sphere of link `link`: g_N (13), w_N (32) along the plane's
/// normal (e_z^I, or the inclined plane's, Model::ground_frame) and the friction of
/// Model::ground_friction in its tangent plane (apply_friction_law, engine/friction_law.hpp: one
/// code path for the flat and the inclined plane, isotropic or anisotropic, either friction
/// point).
ContactPoint ground_contact(const Model& model, FrictionPoint fp, const LinkPose& P, int link,
                            bool front);

/// The same law on terrain contact `c` (a terrain piece's, from the detector: its gap, w_N,
/// point, normal and tangent plane set): W_T of the friction point (the end sphere's centre or a
/// cylinder-side contact's axis point, or the touching point), the law's tangents and scales,
/// mu = the piece's friction (c.mu as detected) in place of the law's largest coefficient.
void terrain_friction(const Model& model, FrictionPoint fp, const LinkPose& P, ContactPoint& c);

}  // namespace snake
