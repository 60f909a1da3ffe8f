#include "geometry/brute_force_detector.hpp"

#include <Eigen/Geometry>  // cross(): declared in Core, defined in Geometry
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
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
    max_radius_ = std::max(max_radius_, obstacles_.back().radius);
  }
  by_x_.resize(obstacles_.size());
  std::iota(by_x_.begin(), by_x_.end(), 0);
  std::stable_sort(by_x_.begin(), by_x_.end(), [&](int a, int b) {
    return obstacles_[static_cast<std::size_t>(a)].center.x() <
           obstacles_[static_cast<std::size_t>(b)].center.x();
  });
  for (const int j : by_x_) x_sorted_.push_back(obstacles_[static_cast<std::size_t>(j)].center.x());
}

void BruteForceDetector::narrow(const LinkPose& P, int i, double link_radius, std::size_t j,
                                double margin, std::vector<ContactPoint>& out) const {
  const AnalyticObstacle& e = obstacles_[j];
  const double reach = link_radius + e.radius + margin;
  const double dx = P.r_G.x() - e.center.x(), dy = P.r_G.y() - e.center.y();
  if (dx * dx + dy * dy > reach * reach) return;  // bounding circles apart by > margin
  analytic_contacts(e, P, links_[static_cast<std::size_t>(i)], i, static_cast<int>(j), margin, out);
}

// The ground-plane bounding circle radius of link i: L_GS |A_xy e_z^B| + L_SC. The norm of a
// unit vector's part needs none of hypot's guards against overflow (issue 29: hypot was 15 % of
// the paper scene's detection); the radius only bounds the pair test below.
static double bounding_radius(const LinkShape& L, const LinkPose& P) {
  return L.L_GS * std::sqrt(P.e_z.x() * P.e_z.x() + P.e_z.y() * P.e_z.y()) + L.L_SC;
}

void BruteForceDetector::all_pairs(const LinkPose& P, int i, double link_radius, double margin,
                                   std::vector<ContactPoint>& out) const {
  for (std::size_t j = 0; j < obstacles_.size(); ++j) narrow(P, i, link_radius, j, margin, out);
}

void BruteForceDetector::detect(const LinkPose* poses, double margin, double /*terrain_margin*/,
                                std::vector<ContactPoint>& out) {
  assert(poses != nullptr || links_.empty());
  constexpr int kWindow = 32;  // obstacles near one link, on the stack (more: all pairs)
  // The members through locals: the narrow phase's stores into `out` may alias them.
  const std::size_t n_links = links_.size(), nu = x_sorted_.size();
  const double* const xs = x_sorted_.data();
  const int* const by_x = by_x_.data();
  for (std::size_t i = 0; i < n_links; ++i) {
    const LinkPose& P = poses[i];
    const int link = static_cast<int>(i);
    const double link_radius = bounding_radius(links_[i], P);
    // narrow() rejects |dx| > reach = link_radius + radius + margin <= half. The slack (1e-9
    // relative) is far above the rounding of dx and reach, so an obstacle outside the window
    // fails narrow()'s test too. A non-finite pose or margin, or a negative margin: all pairs,
    // as narrow() alone decides then.
    const double x = P.r_G.x(), half = link_radius + max_radius_ + margin;
    const double slack = 1e-9 * (1.0 + std::abs(x) + half);
    const double lo = x - half - slack, hi = x + half + slack;
    if (!(margin >= 0.0 && std::isfinite(lo) && std::isfinite(hi))) {
      all_pairs(P, link, link_radius, margin, out);
      continue;
    }
    // The window's obstacles by index, as all pairs would visit them (insertion sort: few).
    int js[kWindow];
    int m = 0;
    std::size_t k = static_cast<std::size_t>(std::lower_bound(xs, xs + nu, lo) - xs);
    for (; k < nu && xs[k] <= hi && m < kWindow; ++k) {
      const int j = by_x[k];
      int b = m++;
      for (; b > 0 && js[b - 1] > j; --b) js[b] = js[b - 1];
      js[b] = j;
    }
    if (k < nu && xs[k] <= hi) {  // more than kWindow near this link
      all_pairs(P, link, link_radius, margin, out);
      continue;
    }
    for (int a = 0; a < m; ++a)
      narrow(P, link, link_radius, static_cast<std::size_t>(js[a]), margin, out);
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
