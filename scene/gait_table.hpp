// Tabulated joint references for `gait.type: reference` (README.md, "Gaits, controllers, slopes"):
// a CSV with header t,alpha_h_1..alpha_h_{n-1},alpha_v_1..alpha_v_{n-1}, angles in degrees.
#pragma once

#include <string>

#include "engine/model.hpp"

namespace snake::io {

/// Reads `path` into gait.table_t / gait.table_values (radians) for a snake of n_joints joints.
/// On a problem returns false and sets `error` to "<name>:<line>:<column>: <message>" (1-based;
/// the column of the offending field, or where a missing one should start), `name` being the
/// path as the user wrote it. Blank lines are skipped; at least one data row is required.
bool load_gait_table(const std::string& path, const std::string& name, int n_joints,
                     GaitParams& gait, std::string& error);

}  // namespace snake::io
