// The obstacle detector seam: what a detector is built from (ContactWorld) and what it answers
// (ObstacleDetector). Implementations: BruteForceDetector (geometry/brute_force_detector.hpp,
// every pair, cylinders and boxes) and FclDetector (geometry/fcl_detector.hpp, FCL's broad
// phase, every shape and terrain). The engine builds a ContactWorld from its Model
// (contact_world in engine/contact.hpp) and calls detect() at the poses of a step.
#pragma once

#include <span>
#include <vector>

#include "geometry/contact_point.hpp"
#include "geometry/pose.hpp"
#include "geometry/shapes.hpp"

namespace snake::geometry {

/// Everything a detector needs, given once to its constructor: the link capsules (one per link,
/// index i = 0..n-1, in the order of the poses given to detect()), the obstacles and terrain
/// pieces (read by the constructor only: the detector keeps what it needs, so the spans need not
/// outlive it), and the ground plane through the origin (terrain contacts that repeat the
/// ground's own rows are left out, see terrain_contacts).
struct ContactWorld {
  std::vector<LinkShape> links;
  std::span<const Obstacle> obstacles;
  std::span<const TerrainPiece> terrain;
  bool has_ground = false;
  Vec3 ground_normal = Vec3::UnitZ();  // unit normal of the ground plane
};

}  // namespace snake::geometry

namespace snake {

/// Finds the obstacle and terrain contacts of all links: detect() appends to `out` the
/// ContactPoints of each link and obstacle whose gap is at most `margin` (it may append farther
/// ones too; the stepper checks g against its activation tolerance): one per cylinder, up to
/// three per box or mesh (features 0, 1, 2 of ContactPoint::feature), link-major,
/// obstacle-minor, feature-minor; a link's terrain contacts follow its obstacle contacts.
/// `poses` holds one LinkPose per link of the ContactWorld the detector was built from.
class ObstacleDetector {
 public:
  virtual ~ObstacleDetector() = default;
  void detect(const LinkPose* poses, double margin, std::vector<ContactPoint>& out) {
    detect(poses, margin, margin, out);
  }
  /// The same with a margin of its own for the terrain contacts (the stepper's is smaller than
  /// the obstacles': a terrain piece within 5 cm of a link is ~150 triangles of a rubble field).
  virtual void detect(const LinkPose* poses, double margin, double terrain_margin,
                      std::vector<ContactPoint>& out) = 0;
  /// The narrow phase of one pair: appends the contacts of link `link` at pose `P` with
  /// `target` (an obstacle or terrain target, see contact_point.hpp) whose g <= margin, as
  /// detect() would for that pair.
  virtual void detect_pair(const LinkPose& P, int link, int target, double margin,
                           std::vector<ContactPoint>& out) = 0;
  /// The same as detect() for the (link, target) pairs of `pairs` only (their features are
  /// ignored, ground targets skipped; each pair at most once, in the order given): the narrow
  /// phase without the broad phase, for re-evaluating known candidates at new poses. Pairs of a
  /// link are expected next to each other (detect()'s order): a repeat is recognised among the
  /// same link's preceding entries.
  void detect_pairs(const LinkPose* poses, const ContactPoint* pairs, int n_pairs, double margin,
                    std::vector<ContactPoint>& out);
};

}  // namespace snake
