// One row of contacts.csv as a value (output/ledger_writers.hpp writes them; the Simulation
// facade returns them): free of the writers, for the public API.
#pragma once

#include "engine/run_ledger.hpp"
#include "geometry/contact_point.hpp"
#include "geometry/pose.hpp"

namespace snake::io {

/// One row of contacts.csv without its time: a contact's normal impulse P_N (a vector in I)
/// and friction impulse P_T summed over an interval of length T [s], and its last step in the
/// interval (`last`: link, target, point, gap, mode). Returned by Simulation::contacts().
struct ContactRow {
  int link = 0;                 // 0-based (written 1-based)
  int target = kGroundFront;    // written as target_name(target)
  Vec3 point = Vec3::Zero();    // x, y, z: the last step's contact point at q_M, in I [m]
  Vec3 normal = Vec3::UnitZ();  // nx, ny, nz: P_N / |P_N|, the last step's normal if P_N = 0
  double fn = 0.0;              // |P_N| / T [N]
  Vec3 ft = Vec3::Zero();       // ft_x, ft_y, ft_z: P_T / T, in I [N]
  double gap = 0.0;             // the last step's gap at q_M [m]
  ContactMode mode = ContactMode::Open;
};

}  // namespace snake::io
