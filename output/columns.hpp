// columns.json: unit and meaning of every column of every CSV a run wrote, from each writer's
// columns() (the same list its header row is made from).
#pragma once

#include <nlohmann/json.hpp>

#include "engine/model.hpp"
#include "output/run_folder.hpp"

namespace snake::io {

/// {"trajectory.csv": [{"name": "t", "unit": "s", "meaning": "..."}, ...], ...} for the files
/// of `outputs` (trajectory with the velocity columns when `velocities`), every column listed
/// in file order.
nlohmann::json columns_json(const Model& model, const OutputSelection& outputs, bool velocities);

}  // namespace snake::io
