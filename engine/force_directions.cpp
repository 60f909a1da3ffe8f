#include "engine/force_directions.hpp"

#include <Eigen/Geometry>  // cross()

#include "engine/friction_law.hpp"
#include "engine/friction_law_body.hpp"
#include "engine/model.hpp"

namespace snake {

Vec6 point_force_direction(const LinkPose& P, const Vec3& point, const Vec3& dir) {
  Vec6 w;
  w.head<3>() = dir;
  w.tail<3>() = P.R.transpose() * (point - P.r_G).cross(dir);
  return w;
}

namespace {

// axis_force_direction with b = R^T dir given.
Vec6 axis_force_direction_b(double s, const Vec3& dir, const Vec3& b) {
  Vec6 w;  // entry by entry: Eigen's comma initializer kept this a call
  w.head<3>() = dir;
  w(3) = -s * b.y();
  w(4) = s * b.x();
  w(5) = 0.0;
  return w;
}

// The friction law's view of a ground or terrain contact c.
SurfaceFrame surface_frame(const Model& model, const ContactPoint& c) {
  SurfaceFrame f;
  f.n = c.normal;
  f.t1 = c.t1;
  f.t2 = c.t2;
  f.s = c.axis_s;
  f.L_SC = model.body(c.link).L_SC;
  return f;
}

}  // namespace

Vec6 axis_force_direction(const LinkPose& P, double s, const Vec3& dir) {
  return axis_force_direction_b(s, dir, P.R.transpose() * dir);
}

BodyFrame body_frame(const LinkPose& P, const Vec3& n, const Vec3& t1, const Vec3& t2) {
  return BodyFrame{P.R.transpose() * n, P.R.transpose() * t1, P.R.transpose() * t2};
}

namespace {

Vec6 normal_direction(const LinkPose& P, const ContactPoint& c) {
  Vec6 w_N;
  switch (c.normal_form) {
    case NormalForm::AxisPoint:
      w_N = point_force_direction(P, c.axis_point, c.normal);
      break;
    case NormalForm::EndSphere:
      // (25): w_H^T = r_HS^T / |r_HS| [A_xy, -A_xy R r_GS~]; transposed, the rotational part is
      // r_GS x (R^T n) (n horizontal, A_xy n = n). (32): the same with n = e_z (or the plane's).
      w_N = axis_force_direction(P, c.axis_s, c.normal);
      break;
    case NormalForm::CylinderSide:
      // (20): w_H = sign(d) [n_ij; (c_ij^T R e_z^B~)^T] with (21) c_ij = (a / s) n_ij = -lambda
      // n_ij (geometry/cylinder_contact.cpp), lambda = axis_s; sign(d) n_ij is the normal, and
      // (c^T R e~)^T = (R^T c) x e_z^B in B_i.
      w_N.head<3>() = c.normal;
      w_N.tail<3>() = (P.R.transpose() * ((-c.axis_s) * c.normal)).cross(Vec3::UnitZ());
      break;
  }
  return w_N;
}

// contact_directions written into W (force_directions: no copy of a returned W).
void contact_directions_into(const LinkPose& P, const ContactPoint& c, ForceDirections& W) {
  W.w_N = normal_direction(P, c);
  W.w_T1 = point_force_direction(P, c.point, c.t1);  // (35)-(36) at the contact point
  W.w_T2 = point_force_direction(P, c.point, c.t2);
}

}  // namespace

ForceDirections contact_directions(const LinkPose& P, const ContactPoint& c) {
  ForceDirections W;
  contact_directions_into(P, c, W);
  return W;
}

ForceDirections force_directions(const Model& model, FrictionPoint fp, const LinkPose& P,
                                 ContactPoint& c) {
  ForceDirections W;
  force_directions(model, fp, P, c, W);
  return W;
}

void force_directions(const Model& model, FrictionPoint fp, const LinkPose& P, ContactPoint& c,
                      ForceDirections& W) {
  if (is_ground_target(c.target) && c.normal_form == NormalForm::EndSphere) {  // engine/ground.hpp
    ground_force_directions(model, fp, P, body_frame(P, c.normal, c.t1, c.t2), c, W);
    return;
  }
  if (!is_ground_target(c.target) && !is_terrain_target(c.target)) {
    contact_directions_into(P, c, W);
    return;
  }
  W.w_N = normal_direction(P, c);
  apply_friction_law(model.ground_friction, c.mu, fp, P, surface_frame(model, c), c, W);
}

void ground_force_directions(const Model& model, FrictionPoint fp, const LinkPose& P,
                             const BodyFrame& B, ContactPoint& c, ForceDirections& W) {
  W.w_N = axis_force_direction_b(c.axis_s, c.normal, B.n);  // (32), as normal_direction
  // apply_friction_law, inline (engine/friction_law_body.hpp).
  friction_law_directions(model.ground_friction, c.mu, fp, P, surface_frame(model, c), B.t1, B.t2,
                          c, W);
}

}  // namespace snake
