// Contacts of one link with a fixed body (the ground, obstacle j or terrain piece k): the gap and
// where the contact sits (the touching point and the axis point, the normal and the tangents).
// Every detector, analytic or FCL-based, produces these (and the engine's ground contact,
// engine/ground.hpp); the engine builds their force directions W in the snake's velocity
// coordinates (engine/force_directions.hpp) and the stepper their rows of the prox problem (60).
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
constexpr bool is_ground_target(int target) {
  return target == kGroundFront || target == kGroundRear;
}
constexpr bool is_obstacle_target(int target) { return target >= 0; }

/// Identifies a contact from one step to the next (warm start, events); see contact_key.
using ContactKey = std::uint64_t;
struct ContactPoint;
/// The key of a contact, unique within a step and independent of the number of obstacles:
/// ground front 2i, ground rear 2i+1 for link i (so a ground key is also the contact's index
/// in arrays of the 2n ground contacts); every other contact (obstacle j or terrain piece k of
/// link i) the composite of its link, target, element and feature with the top bit set:
///   bit 63 | link (15 bits) | target + 2^23 (24 bits) | element (22 bits) | feature (2 bits).
/// The only place that knows the encoding.
ContactKey contact_key(const ContactPoint& c);
/// Whether `key` is a ground sphere contact's (then it is also its index, see contact_key).
constexpr bool is_ground_key(ContactKey key) { return (key >> 63) == 0; }
/// The (link, target) pair of a key (features and elements folded): what events.csv names.
constexpr ContactKey pair_key(ContactKey key) {
  return is_ground_key(key) ? key : key & ~((ContactKey{1} << 24) - 1);
}

/// Which of the paper's expressions turns a contact's geometry into its normal force direction
/// w_N (engine/force_directions.hpp). They give the same vector up to rounding; each shape keeps
/// the one its gap was derived with, and every output's bytes depend on that.
enum class NormalForm : std::uint8_t {
  AxisPoint,     // the gap's gradient at the axis point (boxes, meshes, terrain)
  EndSphere,     // (25), (32): an end sphere's centre, axis_s = +-L_GS (a cylinder's, the ground's)
  CylinderSide,  // (20)-(21): the axis point nearest a cylinder's axis, axis_s = lambda
};

struct ContactPoint {
  int link = 0;  // link index i, 0-based
  int target = kGroundFront;
  // Which contact of the (link, obstacle) pair this is: 0 the nearest point of the whole link,
  // 1 the rear end sphere (centre S_R), 2 the front end sphere (centre S_F) against the obstacle.
  // Boxes and meshes emit the end spheres too, so a link lying flat on a face is held at both
  // ends (like the ground's two end spheres). Always 0 for cylinders and the ground.
  int feature = 0;
  // Terrain only: the triangle of the piece that gives this contact (0-based); else 0.
  int element = 0;
  double g = 0.0;   // gap g_N (13) or g_H (7)/(8) [m]
  double mu = 0.0;  // friction coefficient of the pair [-]
  // Anisotropic friction: the friction set is the ellipse with semi-axes mu * friction_scale(0)
  // along t1 and mu * friction_scale(1) along t2 (maximum dissipation); (1, 1) is Coulomb's
  // disk. Scales are in (0, 1], mu is the larger coefficient. Any contact with a tangent frame
  // can use it: the solver sees only the scales (ContactRows::s1, s2).
  Eigen::Vector2d friction_scale = Eigen::Vector2d::Ones();
  // Scales (forward, backward and across coefficients): when > 0, the semi-axis toward +t1
  // (the force that resists sliding toward -t1) is mu * friction_scale_backward and the one
  // toward -t1 stays mu * friction_scale(0): the friction set is the union of two half-ellipses.
  // 0: the symmetric ellipse.
  double friction_scale_backward = 0.0;
  Vec3 point = Vec3::Zero();    // contact point on the link surface, in I [m]
  Vec3 normal = Vec3::UnitZ();  // unit normal in I, from the fixed body towards the link
  Vec3 t1 = Vec3::UnitX();      // unit tangents in I: the friction directions (w_T1, w_T2)
  Vec3 t2 = Vec3::UnitY();
  // The centre of the touching sphere of radius L_SC on the link's axis, in I [m], and its axial
  // coordinate s: axis_point = r_G + s e_z^B (to rounding) [m], |s| <= L_GS.
  Vec3 axis_point = Vec3::Zero();
  double axis_s = 0.0;
  NormalForm normal_form = NormalForm::AxisPoint;  // how w_N is built from them
};

inline ContactKey contact_key(const ContactPoint& c) {
  if (c.target == kGroundFront) return 2 * static_cast<ContactKey>(c.link);
  if (c.target == kGroundRear) return 2 * static_cast<ContactKey>(c.link) + 1;
  return (ContactKey{1} << 63) | (static_cast<ContactKey>(c.link & 0x7FFF) << 48) |
         (static_cast<ContactKey>((c.target + (1 << 23)) & 0xFFFFFF) << 24) |
         (static_cast<ContactKey>(c.element & 0x3FFFFF) << 2) |
         static_cast<ContactKey>(c.feature & 3);
}

}  // namespace snake
