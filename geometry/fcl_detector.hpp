// FclDetector: FCL's broad phase finds the (link, obstacle) pairs within the margin; the narrow
// phase is analytic where we can (cylinders, boxes) and FCL's GJK for convex meshes.
// No FCL type appears here (pimpl): only geometry/fcl_detector.cpp includes FCL.
#pragma once

#include <memory>
#include <vector>

#include "geometry/detector.hpp"

namespace snake::geometry {

/// Broad phase: every obstacle is a static fcl::CollisionObject in one
/// DynamicAABBTreeCollisionManager, built once in the constructor, with an exact world AABB
/// (cylinder: tall fcl::Cylinder from z = -50 m to +50 m; box: fcl::Box with yaw, extended below
/// the floor; mesh: fcl::Convex of Obstacle::mesh_vertices / mesh_triangles at (center, 0), yaw).
/// The broad phase is 2D: all AABBs are flattened to z = 0 (conservative: the narrow phase
/// rejects a link above a box or mesh), because the tall cylinders' z extent made FCL's top-down
/// tree split along z and degenerate to a linear list.
/// Each call, every link queries the tree with its own exact capsule AABB inflated by `margin`,
/// so a pair whose gap is <= margin is never missed and far obstacles cost one tree descent.
/// Candidate pairs are sorted, so the output order is link-major, obstacle-minor and identical to
/// BruteForceDetector's; a ContactPoint is appended only for g <= margin.
///
/// Narrow phase and accuracy:
///  - Cylinder: cylinder_contact (paper eqs. (5)-(11), (20), (25)): exact to rounding.
///  - Box: box_contacts (golden section on the box signed distance): exact to rounding, and
///    continuous through touching and penetration (FCL's box distance is not needed). Up to
///    3 contacts per link: the nearest point and the two end spheres (ContactPoint::feature).
///  - Mesh (must be convex; FCL uses the convex hull of the vertices): fcl::distance with libccd
///    GJK at tolerance Options::gjk_tolerance (1e-10) gives g to within 1e-6 m (what
///    tests/geometry_fcl_detector_test.cpp asserts) and the nearest point p_obs on the mesh. The
///    link point is then recomputed exactly as the point x of the link axis nearest to p_obs, the
///    normal as n = (x - p_obs) / |x - p_obs| (obstacle -> link), x the axis point of w_N.
///    Guards against FCL's faults: when the unsigned distance is <= Options::touch_tolerance
///    (FCL returns -1 for a touch or penetration), or its nearest points disagree with the
///    distance, we do not trust FCL: libccd's signed distance (EPA) aborts on an assert for some
///    Convex penetrations (seen in our tests), so the fallback is geometric and exact: the
///    signed distance sd of a point to the convex mesh (inside: max over the face planes;
///    outside: min over the triangles of the point-triangle distance) is convex, so
///    g = min over the link axis of sd - L_SC (golden section, ~20-40 us for a small mesh), normal
///    = grad sd at the minimiser. In penetration g is minus the depth of the axis' deepest point
///    (a lower bound of the penetration depth), continuous through g = 0.
///    fallback_count() counts these.
///    As for boxes the two end spheres are contacts too (features 1, 2), with the exact
///    sphere-to-convex gap sd(S_R) - L_SC, sd(S_F) - L_SC and normal grad sd
///    (append_link_features).
///
/// Terrain (ContactWorld::terrain): each piece is an fcl::BVHModel<AABB> of its triangles in a
/// second DynamicAABBTreeCollisionManager (3D AABBs), built once. Each call, every link queries it
/// with the same inflated capsule AABB; for each candidate piece the link keeps a list of the
/// triangles that may come within L_SC + margin + 5 mm of its axis (the BVH's triangles near it,
/// culled by segment_triangle_bound), refilled only when its axis' ends have moved farther than
/// that slack allows; terrain_contacts (geometry/terrain_contact.hpp) culls the list again at the
/// current axis and gives the analytic contacts of the end spheres and the cylinder side
/// (targets terrain_target(k)). The contacts are exactly those of every triangle of the piece. A
/// link's terrain contacts follow its obstacle contacts. Far pieces and triangles cost one tree
/// descent.
///
/// Not thread-safe: detect() reuses internal buffers (no heap allocation in steady state apart
/// from `out`'s growth). Use one instance per thread.
class FclDetector : public ObstacleDetector {
 public:
  struct Options {
    double gjk_tolerance = 1e-10;   // libccd GJK distance tolerance for meshes [m]
    double touch_tolerance = 1e-6;  // unsigned mesh distance below this -> signed query [m]
  };
  explicit FclDetector(const ContactWorld& world);
  FclDetector(const ContactWorld& world, const Options& options);
  ~FclDetector() override;
  FclDetector(const FclDetector&) = delete;
  FclDetector& operator=(const FclDetector&) = delete;

  using ObstacleDetector::detect;
  void detect(const LinkPose* poses, double margin, double terrain_margin,
              std::vector<ContactPoint>& out) override;
  void detect_pair(const LinkPose& P, int link, int target, double margin,
                   std::vector<ContactPoint>& out) override;

  /// Candidate pairs the broad phase returned in the last detect() call.
  int last_candidate_count() const;
  /// Terrain triangles with a feature within the margin (terrain_contacts) in the last detect()
  /// call.
  int last_terrain_triangle_count() const;
  /// Mesh queries that needed the signed-distance or geometric fallback, since construction.
  long fallback_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace snake::geometry
