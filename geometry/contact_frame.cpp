#include "geometry/contact_frame.hpp"

#include <Eigen/Geometry>  // cross(): declared in Core, defined in Geometry

namespace snake::geometry {

Vec6 point_force_direction(const LinkPose& P, const Vec3& point, const Vec3& dir) {
  Vec6 w;
  w.head<3>() = dir;
  w.tail<3>() = P.R.transpose() * (point - P.r_G).cross(dir);
  return w;
}

void set_contact_frame(const LinkPose& P, const Vec3& point, const Vec3& normal, ContactPoint& c) {
  c.point = point;
  c.normal = normal;
  Vec3 t1 = Vec3::UnitZ().cross(normal);
  const double nt = t1.norm();
  // A vertical normal (top face of a box) has no horizontal perpendicular from e_z^I: use e_x^I.
  t1 = nt > 1e-12 ? Vec3(t1 / nt) : Vec3(Vec3::UnitX());
  const Vec3 t2 = normal.cross(t1).normalized();
  c.t1 = t1;
  c.t2 = t2;
  c.w_T1 = point_force_direction(P, point, t1);
  c.w_T2 = point_force_direction(P, point, t2);
}

}  // namespace snake::geometry
