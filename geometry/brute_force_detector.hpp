// BruteForceDetector: every (link, obstacle) pair, analytic gaps only (no FCL).
#pragma once

#include <vector>

#include "geometry/analytic_obstacle.hpp"
#include "geometry/detector.hpp"

namespace snake::geometry {

/// Loops over all n * nu pairs, link-major (link 0 with obstacles 0..nu-1, then link 1, ...),
/// and appends a ContactPoint for each pair with g <= margin.
///  - Cylinders: cylinder_contact (eqs. (5)-(11), (20), (25)), exact.
///  - Boxes: box_contacts (golden section on the box's signed distance, plus the two end
///    spheres: up to 3 contacts per link), exact to rounding.
///  - Meshes and terrain: not supported: the constructor throws std::invalid_argument; use
///    FclDetector.
/// A pair is rejected before the narrow phase when the ground-plane bounding circles of the
/// link (centre r_G,xy, radius L_GS |A_xy e_z^B| + L_SC) and of the obstacle (cylinder: L_H; box:
/// its half diagonal in xy) are farther apart than margin. A sweep along x finds the obstacles
/// that may pass that test (centres within L_GS + L_SC + the largest obstacle radius + margin of
/// the link's centre in x, plus a slack far above rounding): the same contacts in the same order as
/// all n * nu pairs, at O(n log nu) plus the pairs near each link (issue 29: the paper scene's 110
/// pair tests were 2/3 of its detection).
/// detect() does not allocate beyond `out`'s growth; it is const in effect (no mutable state),
/// so one instance may serve several threads.
class BruteForceDetector : public ObstacleDetector {
 public:
  explicit BruteForceDetector(const ContactWorld& world);
  using ObstacleDetector::detect;
  /// No terrain: terrain_margin is not used.
  void detect(const LinkPose* poses, double margin, double terrain_margin,
              std::vector<ContactPoint>& out) override;
  void detect_pair(const LinkPose& P, int link, int target, double margin,
                   std::vector<ContactPoint>& out) override;

 private:
  // The narrow phase of link i (bounding circle radius link_radius) against obstacle j.
  void narrow(const LinkPose& P, int i, double link_radius, std::size_t j, double margin,
              std::vector<ContactPoint>& out) const;
  // All pairs of link i, obstacle by obstacle (the sweep's fallback).
  void all_pairs(const LinkPose& P, int i, double link_radius, double margin,
                 std::vector<ContactPoint>& out) const;
  std::vector<LinkShape> links_;
  std::vector<AnalyticObstacle> obstacles_;
  std::vector<int> by_x_;         // obstacle indices by centre x (ties by index)
  std::vector<double> x_sorted_;  // their centres' x, ascending [m]
  double max_radius_ = 0.0;       // the largest AnalyticObstacle::radius [m]
};

}  // namespace snake::geometry
