// Ground contact of the end spheres (sections II-C, III-B): the gaps g_N (13) and the contacts
// whose force directions, w_N (32) and w_T (35)-(36), engine/force_directions.hpp builds.
#pragma once

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/model.hpp"

namespace snake {

/// g_N of the front (front = true) or rear sphere of link `link` (0-based): z(S) - L_SC (eq. 13),
/// or on an inclined ground n . S - L_SC [m].
inline double ground_gap(const Model& model, const LinkPose& P, int link, bool front) {
  const LinkBody& body = model.body(link);
  const double s = front ? body.L_GS : -body.L_GS;
  // The plane through the origin with normal n (e_z: the paper's z = 0, eq. 13): the sphere
  // centre's distance along n, less L_SC.
  return model.ground_frame.col(2).dot(P.r_G + s * P.e_z) - body.L_SC;
}

/// The ground contact of one end sphere of link `link`: g_N (13), the plane's normal (e_z^I, or
/// the inclined plane's, Model::ground_frame) and tangents, the sphere centre (s = +-L_GS,
/// NormalForm::EndSphere: w_N of (32)) and mu = Model::ground_friction.max_mu(). Its force
/// directions and the friction law's frame (one code path for the flat and the inclined plane,
/// isotropic or anisotropic, either friction point): force_directions, engine/force_directions.hpp.
ContactPoint ground_contact(const Model& model, const LinkPose& P, int link, bool front);
/// The same written into c, every field (c may hold an earlier contact: the stepper builds its
/// contacts in place, in the slots of the last step's), with mu = Model::ground_friction.max_mu()
/// given (mu once a step).
inline void set_ground_contact(const Model& model, double mu, const LinkPose& P, int link,
                               bool front, ContactPoint& c) {
  // (32), (35), (36) with e_z^I, e_x^I, e_y^I replaced by the plane's normal n and tangents t1,
  // t2 (ground_frame's columns; the identity for the paper's ground).
  c.link = link;
  c.target = front ? kGroundFront : kGroundRear;
  c.feature = 0;
  c.element = 0;
  c.friction_scale.setOnes();
  c.friction_scale_backward = 0.0;
  const LinkBody& body = model.body(link);
  const double s = front ? body.L_GS : -body.L_GS;  // r_GiSQi = s e_z in B_i
  c.g = ground_gap(model, P, link, front);
  c.normal = model.ground_frame.col(2);
  c.t1 = model.ground_frame.col(0);
  c.t2 = model.ground_frame.col(1);
  c.axis_point = P.r_G + s * P.e_z;
  c.point = c.axis_point - body.L_SC * c.normal;
  c.axis_s = s;
  c.normal_form = NormalForm::EndSphere;
  c.mu = mu;
}
inline void set_ground_contact(const Model& model, const LinkPose& P, int link, bool front,
                               ContactPoint& c) {
  set_ground_contact(model, model.ground_friction.max_mu(), P, link, front, c);
}

}  // namespace snake
