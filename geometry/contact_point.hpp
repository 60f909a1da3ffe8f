// Contacts of one link with a fixed body (the ground, obstacle j or terrain piece k): the gap,
// its force directions w and where the contact sits. Every detector, analytic or FCL-based,
// produces these (and the engine's ground contact, engine/ground.hpp); the stepper turns them
// into rows of the prox problem (60).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "geometry/pose.hpp"

namespace snake {

/// Targets of a contact, as written in events.csv: ground_front, ground_rear, obstacle_J,
/// terrain_K. target >= 0: obstacle index j (0-based); -1 / -2 the ground plane under the
/// front / rear sphere; <= kTerrainFirst: terrain piece k = kTerrainFirst - target (0-based).
/// Use the helpers below, never the raw numbers.
enum : int { kGroundFront = -1, kGroundRear = -2, kTerrainFirst = -3 };
constexpr int terrain_target(int k) { return kTerrainFirst - k; }
constexpr bool is_terrain_target(int target) { return target <= kTerrainFirst; }
constexpr int terrain_index(int target) { return kTerrainFirst - target; }
constexpr bool is_ground_target(int target) { return target == kGroundFront || target == kGroundRear; }
constexpr bool is_obstacle_target(int target) { return target >= 0; }

/// Identifies a contact from one step to the next (warm start, events); see contact_key.
using ContactKey = std::uint64_t;

struct ContactPoint {
  int link = 0;             // link index i, 0-based
  int target = kGroundFront;
  // Which contact of the (link, obstacle) pair this is: 0 the nearest point of the whole link,
  // 1 the rear end sphere (centre S_R), 2 the front end sphere (centre S_F) against the obstacle.
  // Boxes and meshes emit the end spheres too, so a link lying flat on a face is held at both
  // ends (like the ground's two end spheres). Always 0 for cylinders and the ground.
  int feature = 0;
  // Terrain only: the triangle of the piece that gives this contact (0-based); else 0.
  int element = 0;
  double g = 0.0;           // gap g_N (13) or g_H (7)/(8) [m]
  Vec6 w_N = Vec6::Zero();  // normal force direction: gamma_N = w_N^T u_i (32), (20), (25)
  Vec6 w_T1 = Vec6::Zero(); // tangential force directions (35)-(36); only used when mu > 0
  Vec6 w_T2 = Vec6::Zero();
  double mu = 0.0;          // friction coefficient of the pair [-]
  // Anisotropic friction: the friction set is the ellipse with semi-axes mu * friction_scale(0)
  // along t1 and mu * friction_scale(1) along t2 (maximum dissipation); (1, 1) is Coulomb's
  // disk. Scales are in (0, 1], mu is the larger coefficient. Any contact with a tangent frame
  // can use it: the solver sees only the scales (ContactRows::s1, s2).
  Eigen::Vector2d friction_scale = Eigen::Vector2d::Ones();
  Vec3 point = Vec3::Zero();   // contact point on the link surface, in I [m]
  Vec3 normal = Vec3::UnitZ(); // unit normal in I, from the fixed body towards the link
  Vec3 t1 = Vec3::UnitX();     // unit tangents in I matching w_T1, w_T2 (for force display)
  Vec3 t2 = Vec3::UnitY();
};

}  // namespace snake
