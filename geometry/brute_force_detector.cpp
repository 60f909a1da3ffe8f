#include "geometry/brute_force_detector.hpp"

#include <Eigen/Geometry>  // cross(): declared in Core, defined in Geometry
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace snake::geometry {

BruteForceDetector::BruteForceDetector(const ContactWorld& world) : links_(world.links) {
  if (!world.terrain.empty())
    throw std::invalid_argument("BruteForceDetector: terrain needs FclDetector");
  obstacles_.reserve(world.obstacles.size());
  for (std::size_t j = 0; j < world.obstacles.size(); ++j) {
    const Obstacle& o = world.obstacles[j];
    if (!is_analytic(o))
      throw std::invalid_argument("BruteForceDetector: obstacle " + std::to_string(j + 1) +
                                  " is a mesh; mesh obstacles need FclDetector");
    obstacles_.push_back(make_analytic(o));
  }
}

void BruteForceDetector::narrow(const LinkPose& P, int i, double link_radius, std::size_t j,
                                double margin, std::vector<ContactPoint>& out) const {
  const AnalyticObstacle& e = obstacles_[j];
  const double reach = link_radius + e.radius + margin;
  const double dx = P.r_G.x() - e.center.x(), dy = P.r_G.y() - e.center.y();
  if (dx * dx + dy * dy > reach * reach) return;  // bounding circles apart by > margin
  analytic_contacts(e, P, links_[static_cast<std::size_t>(i)], i, static_cast<int>(j), margin, out);
}

// The ground-plane bounding circle radius of link i: L_GS |A_xy e_z^B| + L_SC.
static double bounding_radius(const LinkShape& L, const LinkPose& P) {
  return L.L_GS * std::hypot(P.e_z.x(), P.e_z.y()) + L.L_SC;
}

void BruteForceDetector::detect(const LinkPose* poses, double margin, double /*terrain_margin*/,
                                std::vector<ContactPoint>& out) {
  assert(poses != nullptr || links_.empty());
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const LinkPose& P = poses[i];
    const double link_radius = bounding_radius(links_[i], P);
    for (std::size_t j = 0; j < obstacles_.size(); ++j)
      narrow(P, static_cast<int>(i), link_radius, j, margin, out);
  }
}

void BruteForceDetector::detect_pair(const LinkPose& P, int link, int target, double margin,
                                     std::vector<ContactPoint>& out) {
  assert(link >= 0 && static_cast<std::size_t>(link) < links_.size());
  if (!is_obstacle_target(target) || static_cast<std::size_t>(target) >= obstacles_.size())
    return;  // no terrain here (the constructor refuses it)
  narrow(P, link, bounding_radius(links_[static_cast<std::size_t>(link)], P),
         static_cast<std::size_t>(target), margin, out);
}

}  // namespace snake::geometry
