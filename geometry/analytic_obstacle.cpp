#include "geometry/analytic_obstacle.hpp"

#include <cassert>
#include <cmath>

namespace snake::geometry {

AnalyticObstacle make_analytic(const Obstacle& o) {
  assert(is_analytic(o));
  AnalyticObstacle e;
  e.shape = o.shape;
  e.center = o.center;
  e.mu = o.friction;
  if (o.shape == Obstacle::Shape::Box) {
    e.box = box_shape(o);
    e.radius = 0.5 * std::hypot(o.size.x(), o.size.y());
  } else {
    e.cylinder = VerticalCylinder{o.center, o.radius};
    e.radius = o.radius;
  }
  return e;
}

void analytic_contacts(const AnalyticObstacle& e, const LinkPose& P, const LinkShape& L, int link,
                       int target, double margin, std::vector<ContactPoint>& out) {
  if (e.shape == Obstacle::Shape::Box) {
    box_contacts(P, L, e.box, link, target, e.mu, margin, out);
    return;
  }
  const ContactPoint c = cylinder_contact(P, L, e.cylinder, link, target, e.mu);
  if (c.g <= margin) out.push_back(c);
}

}  // namespace snake::geometry
