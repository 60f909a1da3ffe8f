// Analytic contact of a link capsule with a box obstacle (beyond the paper). Eigen only.
//
// The box: centre (center.x, center.y) in the ground plane, rotated by `yaw` about e_z^I, full
// extents `size`, standing on the ground: z in [0, size.z]. For contact it is extended below
// the floor to z = -kBoxBelowFloor (like the cylinders), so its bottom face never makes contacts.
//
// Gap: with phi(x) the exact signed distance of a point to the box (negative inside) and
// x(t) = S_R + t (S_F - S_R) the link axis, g = min_t phi(x(t)) - L_SC. phi is convex, so the
// minimum is found by golden-section search on t in [0, 1] (kBoxIterations steps, bracket
// 2 L_GS * 0.618^80 ~ 4e-18 m: the gap is exact to rounding). When the capsule and the box are
// apart this is their exact distance; in penetration it is minus the depth of the axis' deepest
// point (a lower bound of the penetration depth, continuous through g = 0).
// Normal: the gradient of phi at the minimiser x* (outside: from the nearest box point to x*;
// inside: the normal of the nearest face), obstacle -> link. The engine's w_N = [n; R^T ((x* -
// r_G) x n)] at the axis point x* is the gradient of g (envelope theorem), exact wherever phi is
// differentiable at x*.
// When the axis is parallel to a face the minimiser is not unique; golden section returns one
// point of the flat part (deterministic), in practice an end of the link, not always the same
// one. One contact there lets the link yaw about it and the other end sink into the face, so
// box_contacts (what the detectors use) adds the two end spheres as contacts of their own
// (ContactPoint::feature 1, 2), as the ground does: a link lying flat is held at both ends.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/contact_point.hpp"
#include "geometry/cylinder_contact.hpp"
#include "geometry/pose.hpp"
#include "geometry/shapes.hpp"

namespace snake::geometry {

inline constexpr double kBoxBelowFloor = 1.0;  // box extended below z = 0 by this [m]
inline constexpr int kBoxIterations = 80;      // golden-section steps [-]

/// A box in the form the contact uses: centre and half extents in its own frame.
struct BoxShape {
  Vec3 center = Vec3::Zero();  // centre in I (z included) [m]
  Vec3 half = Vec3::Ones();    // half extents [m]
  double cos_yaw = 1.0, sin_yaw = 0.0;
};

/// The contact box of an Obstacle of Shape::Box (extended below the floor).
BoxShape box_shape(const Obstacle& box);

/// Signed distance of x (in I) to the box [m]; *grad (if not null) receives its unit gradient in I.
double box_signed_distance(const BoxShape& B, const Vec3& x, Vec3* grad);

/// Contact of link P with box B; fills every field as cylinder_contact does (normal in 3D).
ContactPoint box_contact(const LinkPose& P, const LinkShape& link, const BoxShape& B,
                         int link_index, int target, double mu);

/// The up to three contacts of link P with box B (ContactPoint::feature): 0 the nearest point of
/// the link (box_contact), 1 / 2 the rear / front end sphere (centre S_R / S_F, radius L_SC)
/// against the box. Appends to `out` those with g <= margin, feature 0 only when it is not an
/// end sphere already (see nearest_is_distinct).
void box_contacts(const LinkPose& P, const LinkShape& link, const BoxShape& B, int link_index,
                  int target, double mu, double margin, std::vector<ContactPoint>& out);

/// The contact of the sphere of radius L_SC centred at the link's axis point x with a convex body
/// whose signed distance at x is phi with unit gradient n (obstacle -> link): g = phi - L_SC,
/// point x - L_SC n, axis point x (w_N = [n; R^T ((x - r_G) x n)]). `feature` as in ContactPoint.
ContactPoint sphere_contact(const LinkPose& P, const LinkShape& link, const Vec3& x, double phi,
                            const Vec3& n, int link_index, int target, double mu, int feature);

/// Feature 0 is dropped as a duplicate when its axis parameter t (0 at S_R, 1 at S_F) is within
/// this of an end, or its gap is not below both end spheres' gaps by more than kFeatureGapTol
/// (then an end sphere is a nearest point too: a link parallel to a face) [-], [m].
inline constexpr double kFeatureEndTol = 1e-9;
inline constexpr double kFeatureGapTol = 1e-9;

/// Whether feature 0 (gap g at axis parameter t, 0 at S_R, 1 at S_F) is a contact of its own,
/// not a duplicate of an end sphere (gaps g_rear, g_front): t not within kFeatureEndTol of an end
/// and g below both end gaps by more than kFeatureGapTol. The gaps must be exact (to rounding).
bool nearest_is_distinct(double t, double g, double g_rear, double g_front);

/// Appends the features of one (link, obstacle) pair in the order 0, 1, 2: `nearest` if
/// `keep_nearest` (see nearest_is_distinct), then the end spheres `rear`, `front`; each only if
/// its g <= margin.
void append_link_features(const ContactPoint& nearest, bool keep_nearest, const ContactPoint& rear,
                          const ContactPoint& front, double margin, std::vector<ContactPoint>& out);

/// The gap alone [m].
double box_gap(const LinkPose& P, const LinkShape& link, const BoxShape& B);

}  // namespace snake::geometry
