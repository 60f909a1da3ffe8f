// The analytic narrow phase shared by both detectors: an obstacle whose contact with a link
// capsule has a closed form (a vertical cylinder, eqs. (5)-(11), (20), (25); a box, by its
// signed distance) prepared once from the scene's Obstacle, and the one shape dispatch of
// those contacts. BruteForceDetector runs it on every pair, FclDetector on the pairs its broad
// phase finds (and adds meshes, whose contact needs FCL).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/box_contact.hpp"
#include "geometry/cylinder_contact.hpp"
#include "geometry/shapes.hpp"

namespace snake::geometry {

struct AnalyticObstacle {
  Obstacle::Shape shape = Obstacle::Shape::Cylinder;
  VerticalCylinder cylinder;                         // Shape::Cylinder
  BoxShape box;                                      // Shape::Box
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // ground-plane bounding circle centre [m]
  double radius = 0.0;  // its radius (cylinder: L_H; box: half diagonal in xy) [m]
  double mu = 0.0;      // friction with the links [-]
};

/// Whether `o` has an analytic contact (cylinders and boxes; meshes do not).
inline bool is_analytic(const Obstacle& o) { return o.shape != Obstacle::Shape::Mesh; }

/// The analytic form of a cylinder or box obstacle (precondition: is_analytic(o)).
AnalyticObstacle make_analytic(const Obstacle& o);

/// Appends the contacts of link `link` (capsule L at pose P) with obstacle `target` whose gap
/// is at most margin: one for a cylinder, up to three for a box (box_contacts).
void analytic_contacts(const AnalyticObstacle& e, const LinkPose& P, const LinkShape& L, int link,
                       int target, double margin, std::vector<ContactPoint>& out);

}  // namespace snake::geometry
