#include "engine/ground.hpp"

#include "engine/friction_law.hpp"

namespace snake {

double ground_gap(const Model& model, const LinkPose& P, int link, bool front) {
  const LinkBody& body = model.body(link);
  const double s = front ? body.L_GS : -body.L_GS;
  // The plane through the origin with normal n (e_z: the paper's z = 0, eq. 13): the sphere
  // centre's distance along n, less L_SC.
  return model.ground_frame.col(2).dot(P.r_G + s * P.e_z) - body.L_SC;
}

ContactPoint ground_contact(const Model& model, FrictionPoint fp, const LinkPose& P, int link,
                            bool front) {
  // (32), (35), (36) with e_z^I, e_x^I, e_y^I replaced by the plane's normal n and tangents t1,
  // t2 (ground_frame's columns; the identity for the paper's ground).
  ContactPoint c;
  c.link = link;
  c.target = front ? kGroundFront : kGroundRear;
  const LinkBody& body = model.body(link);
  SurfaceFrame f;
  f.n = model.ground_frame.col(2);
  f.t1 = model.ground_frame.col(0);
  f.t2 = model.ground_frame.col(1);
  f.s = front ? body.L_GS : -body.L_GS;  // r_GiSQi = s e_z in B_i
  f.L_SC = body.L_SC;
  c.g = ground_gap(model, P, link, front);
  const Vec3 b = P.R.transpose() * f.n;
  c.w_N << f.n, Vec3(-f.s * b.y(), f.s * b.x(), 0.0);  // (32)
  c.point = P.r_G + f.s * P.e_z - f.L_SC * f.n;
  c.normal = f.n;
  apply_friction_law(model.ground_friction, model.ground_friction.max_mu(), fp, P, f, c);
  return c;
}

void terrain_friction(const Model& model, FrictionPoint fp, const LinkPose& P, ContactPoint& c) {
  const LinkBody& body = model.body(c.link);
  SurfaceFrame f;
  f.n = c.normal;
  f.t1 = c.t1;
  f.t2 = c.t2;
  f.L_SC = body.L_SC;
  // Feature 1 / 2: the rear / front sphere's centre; 0: the side's axis point, L_SC above the
  // touching point (geometry/terrain_contact.hpp).
  f.s = c.feature == 1   ? -body.L_GS
        : c.feature == 2 ? body.L_GS
                         : P.e_z.dot(c.point + body.L_SC * c.normal - P.r_G);
  apply_friction_law(model.ground_friction, c.mu, fp, P, f, c);
}

}  // namespace snake
