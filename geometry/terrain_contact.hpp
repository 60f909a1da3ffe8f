// Analytic contact of a link capsule with terrain triangles (beyond the paper). Eigen only.
//
// A terrain piece is a static triangle surface (any mesh, convex or not; heightfields and box
// steps are triangulated). Each triangle T is a convex body, and the link stays clear of the
// terrain exactly when it stays clear of every triangle, so every triangle near the link gives
// contacts of its own, each the exact distance between a convex part of the link and T:
//   feature 1 / 2: the rear / front end sphere (centre S_R / S_F): g = |S - q| - L_SC with q the
//                  point of T nearest to S (Ericson 5.1.5), normal n = (S - q) / |S - q|; none
//                  when q is on T's boundary (S not over the face) and every edge q lies on is
//                  flat (TriangleSurface::flat_edges): the coplanar neighbour, as near, gives the
//                  surface's contact there (else the next cell of a flat stretch gave look-ahead
//                  contacts with tilted normals that braked and launched a sliding link);
//   feature 0:     the cylinder side, when the link axis' nearest point to T lies strictly inside
//                  the axis (then it is on an edge of T: a point of the axis over the face is
//                  never a strict interior minimum, the plane distance being linear along the
//                  axis): segment-segment closest points of the axis and the three edges (but
//                  not the flat ones between two coplanar triangles, TriangleSurface::
//                  flat_edges), kept only when its distance is below both end spheres' by
//                  kFeatureGapTol.
// The engine's force directions (engine/force_directions.hpp) are the gap gradients (envelope
// theorem, as for boxes and meshes): w_N = [n; R^T ((x - r_G) x n)] at the axis point x; W_T
// along the tangents of set_contact_frame by the skin's friction law, as the ground plane's
// (35)-(36), of the velocity of the axis point (friction_point sphere_centre) or of the touching
// material point.
// Distances are unsigned: valid while the sphere centres and the axis stay off the surface,
// i.e. for any penetration shallower than L_SC (the stepper's stop threshold is far below it).
//
// Contact sets at creases and vertices (what keeps them from sinking or jittering): all contacts
// of the link (every feature, every triangle) are sorted by gap, and a contact is kept unless a
// kept one (of smaller or equal gap) is about the same row: its normal within
// kTerrainNormalAngle and either the same end sphere (whose contacts all act at its centre) or,
// when a side contact is involved, a contact point within kTerrainSideMergeDistance L_GS (side
// contacts act at their own points along the axis). A sphere in a V-groove or at a crease keeps
// one contact per face (two independent rows: it cannot sink into either face); neighbouring
// triangles of one flat face, or the two faces of a convex edge seen from a point past the edge,
// give (nearly) the same normal and are merged into one row, so the contact problem never gets
// (near-)duplicate rows. The link across two vertices of a bump keeps a side row at each (they
// differ in the moment: with one of them the link turns about it into the other), and a side
// contact deeper than an end sphere's next to it is the one kept (docs/measurements.md).
// Triangles whose contact is farther than the margin are skipped.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/contact_point.hpp"
#include "geometry/cylinder_contact.hpp"
#include "geometry/pose.hpp"

namespace snake::geometry {

/// Two contacts of one feature whose normals make less than this angle are merged [rad].
inline constexpr double kTerrainNormalAngle = 10.0 * 3.14159265358979323846 / 180.0;

/// A side contact (feature 0) and another contact of about the same normal whose contact points
/// are closer than this many L_GS are one row (the nearer is kept) [-]. 0.2 L_GS = 2 cm for the
/// paper's links, half a rubble.json cell: side contacts at neighbouring vertices stay two rows
/// (the measurement behind 0.2: docs/measurements.md).
inline constexpr double kTerrainSideMergeDistance = 0.2;

/// What the narrow phase's cull reads of one triangle (TriangleSurface::bounds): its centroid,
/// the radius of the centroid's sphere through the corners, its unit normal and the plane's
/// offset (normal . x = offset on its plane; a zero normal for a degenerate triangle).
struct TriangleBound {
  Vec3 centre;
  double rho;
  Vec3 normal;
  double offset;
};

/// A triangle surface in I: vertices and index triples.
struct TriangleSurface {
  const Vec3* vertices = nullptr;
  const Eigen::Vector3i* triangles = nullptr;
  int n_triangles = 0;
  // Per triangle (or null: none): bit k set when edge k (corner k to k + 1) lies between two
  // coplanar triangles (see flat_edges): no feature of the surface, no side contact.
  const std::uint8_t* flat_edges = nullptr;
  // Per triangle (or null: no cull, every triangle given gets the exact features): the cull's
  // data (triangle_bounds). With it, terrain_contacts skips a triangle, or an end sphere's
  // feature of it, whose lower bound (segment_triangle_bound) is farther than L_SC + margin:
  // the same contacts, bit for bit, for a fraction of the work (issue 29).
  const TriangleBound* bounds = nullptr;
};

/// The TriangleBound of every triangle.
std::vector<TriangleBound> triangle_bounds(const std::vector<Vec3>& vertices,
                                           const std::vector<Eigen::Vector3i>& triangles);

/// A cull rejects only what is farther than its reach by more than this [m] (rounding of the
/// bounds and of the exact features, ~1e-15 m at terrain coordinates, is far below it).
inline constexpr double kTerrainCullTol = 1e-9;

/// A lower bound of the distance between the segment [A, A + D] and triangle abc (its
/// TriangleBound tb): the larger of two separations, along the unit vector u from the segment's
/// point X nearest to the centroid towards the centroid (every point of the segment has
/// u . x <= u . X, so the distance is at least min over the corners of u . (v - X): never less
/// than the bounding sphere's |centroid - X| - rho), and along the normal, when A and A + D lie
/// on one side of the plane (the smaller of their plane distances).
double segment_triangle_bound(const Vec3& A, const Vec3& D, const Vec3& a, const Vec3& b,
                              const Vec3& c, const TriangleBound& tb);

/// The flat edges of a triangle surface (TriangleSurface::flat_edges): an edge shared by
/// exactly two triangles in one plane (to rounding: the flat stretches of a heightfield, the
/// diagonals of a box's faces). Under a link lying on a flat stretch the axis' nearest point to
/// a single triangle is often on such an edge, strictly inside the axis; that side contact
/// would only repeat the end spheres' (one redundant row per edge under the link, on which the
/// contact problem stalled: rubble.json, the zero heights between the stones).
std::vector<std::uint8_t> flat_edges(const std::vector<Vec3>& vertices,
                                     const std::vector<Eigen::Vector3i>& triangles);

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Closest points of segments [P0, P1] and [Q0, Q1]: parameters s, u in [0, 1] (Ericson 5.1.9).
void closest_segment_segment(const Vec3& P0, const Vec3& P1, const Vec3& Q0, const Vec3& Q1,
                             double& s, double& u);

/// Scratch of terrain_contacts (reused, no allocation in steady state).
struct TerrainScratch {
  struct Candidate {  // a feature within the margin, before the merge
    double g;
    int feature, element;
    Vec3 x, normal, point;  // axis point (sphere centre or side), unit normal, contact point
  };
  std::vector<Candidate> candidates;
  std::vector<int> order, kept;  // candidates' indices: by gap; kept by the merge
  // What the last terrain_contacts call left: every triangle it did not cull, with the smallest
  // distance of its features computed there (end spheres and edges, before the side's and the
  // flat edges' rules; INFINITY when all were beyond the reach). Each of those distances moves
  // no more than the axis' ends do (see FclDetector's record of a link's last call).
  struct Examined {
    double nearest;  // [m]
    int t;
  };
  std::vector<Examined> examined;
};

/// The contacts of link P with the triangles `tri_ids` (indices into S) of terrain piece
/// `target` (a terrain target, see terrain_target), friction mu: per feature (0 side, 1 rear,
/// 2 front sphere) the merged set described above, each with g <= margin; with `ground_normal`
/// (the model's ground plane through the origin with this unit normal is there too: e_z, or the
/// inclined plane's normal) an end sphere's terrain contact is left out when the ground's own
/// contact of that sphere is the same row: normal within kTerrainNormalAngle of the plane's
/// and a gap not below the ground gap (terrain lying on the ground, e.g. a heightfield's
/// zero heights, would otherwise duplicate the ground's rows and make the problem singular);
/// appended to `out` in the order feature 1, 2, 0 (spheres first), each by increasing gap.
/// ContactPoint::element is the triangle. Returns the number of triangles with a feature
/// within the margin (before the merge and the ground's rule).
int terrain_contacts(const LinkPose& P, const LinkShape& link, const TriangleSurface& S,
                     const int* tri_ids, int n_ids, int link_index, int target, double mu,
                     double margin, TerrainScratch& scratch, std::vector<ContactPoint>& out,
                     const Vec3* ground_normal = nullptr);

/// The smallest gap of link P to the triangles `tri_ids` of S (the minimum over the features).
double terrain_gap(const LinkPose& P, const LinkShape& link, const TriangleSurface& S,
                   const int* tri_ids, int n_ids);

}  // namespace snake::geometry
