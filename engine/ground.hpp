// Ground contact of the end spheres (sections II-C, III-B): the gaps g_N (13) and the contacts
// whose force directions, w_N (32) and w_T (35)-(36), engine/force_directions.hpp builds.
#pragma once

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/model.hpp"

namespace snake {

/// g_N of the front (front = true) or rear sphere of link `link` (0-based): z(S) - L_SC (eq. 13),
/// or on an inclined ground n . S - L_SC [m].
double ground_gap(const Model& model, const LinkPose& P, int link, bool front);

/// The ground contact of one end sphere of link `link`: g_N (13), the plane's normal (e_z^I, or
/// the inclined plane's, Model::ground_frame) and tangents, the sphere centre (s = +-L_GS,
/// NormalForm::EndSphere: w_N of (32)) and mu = Model::ground_friction.max_mu(). Its force
/// directions and the friction law's frame (one code path for the flat and the inclined plane,
/// isotropic or anisotropic, either friction point): force_directions, engine/force_directions.hpp.
ContactPoint ground_contact(const Model& model, const LinkPose& P, int link, bool front);
/// The same written into c, a default ContactPoint (the stepper builds its contacts in place).
void set_ground_contact(const Model& model, const LinkPose& P, int link, bool front,
                        ContactPoint& c);

}  // namespace snake
