// The scene's `terrain` list (README.md, "Scene files", terrain pieces): static ground pieces of
// type mesh, heightfield or box, each triangulated into TerrainPiece::vertices / triangles in I.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "engine/model.hpp"
#include "scene/scene_reader.hpp"

namespace snake::io {

/// Reads `value` (the `terrain` array) into `out`. Relative files resolve against `base_dir`;
/// a piece without `friction` gets `default_friction` (the ground's). Heightfield CSV: heights
/// in m, no header, one row per line, every row of the same length (at least 2 x 2). Problems
/// go to `err` as "<file>: terrain[K].<field>: <message>", with the other sections' messages.
void read_terrain(const nlohmann::json& value, const std::string& base_dir, double default_friction,
                  std::vector<TerrainPiece>& out, Errors& err);

/// Reads a heightfield CSV; on failure returns false with `error` naming the line.
bool read_heightfield_csv(const std::string& path, std::vector<double>& heights, int& rows,
                          int& cols, std::string& error);

}  // namespace snake::io
