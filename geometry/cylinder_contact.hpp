// Analytic contact of link i (a capsule) with obstacle j, a vertical cylinder of infinite height
// (section II-B and III-A of the paper, eqs. (5)-(11), (20)-(21), (25)). Eigen only.
//
// Link i: the segment S_R..S_F = r_G -/+ L_GS e_z^B of radius L_SC. Obstacle j: the vertical line
// through H_j = (r_H, 0) of radius L_H. Both bodies are Minkowski sums (segment + ball, vertical
// line + horizontal disc), so their distance is the 2D distance from H_j to the projection of the
// segment onto the ground plane, minus L_H + L_SC. The nearest point of the projected segment is:
//   interior -> cylinder-cylinder gap (7), force direction (20)-(21);
//   an end   -> cylinder-sphere gap (8) with r_HS of (10)/(11), force direction (25)
// (the directions are built by the engine, engine/force_directions.hpp).
// The gap is C^1 across the switch (both formulas give the same g and w there).
//
// Conventions: u_i = (v_G in I, omega in B_i); gamma = w^T u_i = dg/dt along qdot = F(q) u.
//
// Degenerate cases (each a point where the true gap is not differentiable; we pick one element of
// its generalised gradient, always the same one for the same input):
//  - vertical link, s = |e_z^I x e_z^B| <= kVerticalTol: n_ij of (5) is undefined and both spheres
//    project to the same point; the sphere formula (8), (25) holds and we take the LOWER sphere
//    (smaller z; the rear one on a tie).
//  - obstacle axis crossing the link's projected axis, d_ij = 0 (deep penetration,
//    g = -(L_H + L_SC)): sign(0) := +1, i.e. the normal is +n_ij.
//  - r_HS = 0 (sphere centre right above H_j): the normal is +n_ij, or e_x^I for a vertical link.
// Penetration: for g < 0 the formulas stay the paper's (a signed 2D distance), exact for the
// shallow penetrations the stepper allows.
#pragma once

#include <Eigen/Core>

#include "geometry/contact_point.hpp"
#include "geometry/pose.hpp"
#include "geometry/shapes.hpp"

namespace snake::geometry {

/// Below this s = |e_z^I x e_z^B| a link is treated as vertical [-].
inline constexpr double kVerticalTol = 1e-12;

/// Which part of the link is nearest to the obstacle.
enum class CylinderFeature { Cylinder, SphereFront, SphereRear };

/// A vertical cylinder obstacle.
struct VerticalCylinder {
  Eigen::Vector2d r_H = Eigen::Vector2d::Zero();  // axis position in the ground plane [m]
  double L_H = 0.2;                               // radius [m]
};

/// Contact of link `P` with cylinder `H`. Fills every field of the returned ContactPoint:
/// link/target as given, g of (7) or (8), point on the link surface (I), normal (unit,
/// horizontal, obstacle -> link), t1 = e_z^I x normal, t2 = e_z^I, the axis point and its
/// coordinate with the form of w_N (NormalForm::CylinderSide for (20), EndSphere for (25)), mu.
/// `feature`, if not null, receives the branch taken.
ContactPoint cylinder_contact(const LinkPose& P, const LinkShape& link, const VerticalCylinder& H,
                              int link_index, int target, double mu,
                              CylinderFeature* feature = nullptr);

/// The gap alone (eq. (7) or (8)), same branches as cylinder_contact [m].
double cylinder_gap(const LinkPose& P, const LinkShape& link, const VerticalCylinder& H);

}  // namespace snake::geometry
