// The scene's `terrain` list (contract, "Additions", "Terrain"): static ground pieces of type
// mesh, heightfield or box, each triangulated into TerrainPiece::vertices / triangles in I.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "engine/model.hpp"

namespace snake::io {

/// Problems found, as (field, message), e.g. ("terrain[1].cell", "must be > 0").
using FieldErrors = std::vector<std::pair<std::string, std::string>>;

/// Reads `value` (the `terrain` array) into `out`. Relative files resolve against `base_dir`;
/// a piece without `friction` gets `default_friction` (the ground's). Heightfield CSV: heights
/// in m, no header, one row per line, every row of the same length (at least 2 x 2).
void read_terrain(const nlohmann::json& value, const std::string& base_dir, double default_friction,
                  std::vector<TerrainPiece>& out, FieldErrors& errors);

/// Reads a heightfield CSV; on failure returns false with `error` naming the line.
bool read_heightfield_csv(const std::string& path, std::vector<double>& heights, int& rows,
                          int& cols, std::string& error);

}  // namespace snake::io
