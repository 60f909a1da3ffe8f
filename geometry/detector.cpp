#include "geometry/detector.hpp"

#include <cassert>

namespace snake {

void ObstacleDetector::detect_pairs(const LinkPose* poses, const ContactPoint* pairs, int n_pairs,
                                    double margin, std::vector<ContactPoint>& out) {
  assert(n_pairs >= 0 && (pairs != nullptr || n_pairs == 0));
  for (int k = 0; k < n_pairs; ++k) {
    const ContactPoint& c = pairs[k];
    if (is_ground_target(c.target)) continue;  // the ground plane: not a detector pair
    bool seen = false;  // each pair once (a link's terrain contacts need not be adjacent)
    for (int b = k - 1; b >= 0 && pairs[b].link == c.link && !seen; --b)
      seen = pairs[b].target == c.target;
    if (seen) continue;
    detect_pair(poses[c.link], c.link, c.target, margin, out);
  }
}

}  // namespace snake
