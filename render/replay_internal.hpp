// Between the replay's two files (render/replay.hpp is the interface).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "render/replay.hpp"

namespace snake::render {

/// Reads RUN_DIR's scene.json, trajectory.csv and (if present) contacts.csv into the page's
/// data object; sets result.samples and result.contacts. False with `error` naming the file.
bool replay_data(const std::string& run_dir, nlohmann::json& data, ReplayResult& result,
                 std::string& error);

}  // namespace snake::render
