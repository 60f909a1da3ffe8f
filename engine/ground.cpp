#include "engine/ground.hpp"

namespace snake {

double ground_gap(const Model& model, const LinkPose& P, int link, bool front) {
  const LinkBody& body = model.body(link);
  const double s = front ? body.L_GS : -body.L_GS;
  // The plane through the origin with normal n (e_z: the paper's z = 0, eq. 13): the sphere
  // centre's distance along n, less L_SC.
  return model.ground_frame.col(2).dot(P.r_G + s * P.e_z) - body.L_SC;
}

ContactPoint ground_contact(const Model& model, const LinkPose& P, int link, bool front) {
  ContactPoint c;
  set_ground_contact(model, P, link, front, c);
  return c;
}

void set_ground_contact(const Model& model, const LinkPose& P, int link, bool front,
                        ContactPoint& c) {
  // (32), (35), (36) with e_z^I, e_x^I, e_y^I replaced by the plane's normal n and tangents t1,
  // t2 (ground_frame's columns; the identity for the paper's ground).
  c.link = link;
  c.target = front ? kGroundFront : kGroundRear;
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
  c.mu = model.ground_friction.max_mu();
}

}  // namespace snake
