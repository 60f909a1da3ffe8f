#include "geometry/contact_frame.hpp"

#include <Eigen/Geometry>  // cross(): declared in Core, defined in Geometry

namespace snake::geometry {

void set_contact_frame(const Vec3& point, const Vec3& normal, ContactPoint& c) {
  c.point = point;
  c.normal = normal;
  Vec3 t1 = Vec3::UnitZ().cross(normal);
  const double nt = t1.norm();
  // A vertical normal (top face of a box) has no horizontal perpendicular from e_z^I: use e_x^I.
  t1 = nt > 1e-12 ? Vec3(t1 / nt) : Vec3(Vec3::UnitX());
  const Vec3 t2 = normal.cross(t1).normalized();
  c.t1 = t1;
  c.t2 = t2;
}

void set_axis_point(const LinkPose& P, const Vec3& x, ContactPoint& c) {
  c.axis_point = x;
  c.axis_s = P.e_z.dot(x - P.r_G);
  c.normal_form = NormalForm::AxisPoint;
}

}  // namespace snake::geometry
