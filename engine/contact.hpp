// The engine's side of the contact seam: the contact types themselves (ContactPoint, the
// target codes, ObstacleDetector) are geometry's (geometry/contact_point.hpp,
// geometry/detector.hpp); the stepper turns ContactPoints into rows of the prox problem (60).
// Here: what the engine adds, the detector's input built from a Model and the force of a
// contact after a step.
#pragma once

#include <Eigen/Core>

#include "engine/kinematics.hpp"
#include "engine/model.hpp"
#include "geometry/contact_point.hpp"
#include "geometry/detector.hpp"

namespace snake {

/// What a detector is built from (geometry/detector.hpp): the model's link capsules (one per
/// link, from body(i)), obstacles, terrain and ground plane. The obstacle and terrain views
/// point into `model`, which must outlive the detector's constructor only.
geometry::ContactWorld contact_world(const Model& model);

/// The contact force of one active contact after a step, for display and analysis.
struct ContactForce {
  int link = 0;
  int target = kGroundFront;
  Vec3 point = Vec3::Zero();           // in I [m]
  Vec3 normal_force = Vec3::Zero();    // Lambda_N / dt along the normal, in I [N]
  Vec3 friction_force = Vec3::Zero();  // Lambda_T / dt, in I [N]
};

}  // namespace snake
