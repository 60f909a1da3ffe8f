// Generated obstacles: the scene's `obstacle_field` (README.md, "Scene files"), expanded into
// cylinders appended to `obstacles` when the scene is read, so the resolved scene lists them.
//
//   {"type": "random", "seed": 1, "region": [[x0, y0], [x1, y1]], "density": 2.0,
//    "radius": [0.05, 0.2], "min_spacing": 0.3, "keep_clear": 0.1}
//     round(density * area) cylinders, centres uniform in the region, radii uniform in the
//     range (a number: all alike), placed in turn by rejection: a candidate is dropped when its
//     surface comes closer than `min_spacing` to an obstacle already placed, or closer than
//     `keep_clear` to the starting snake's surface. Same seed, same obstacles (own uniform
//     mapping of std::mt19937_64, so every platform draws the same numbers).
//   {"type": "rows", "x0": -1.2, "spacing": 0.8, "clearance": 0.15, "count": 10, "radii": [...]}
//     the paper-like layout: obstacle j (0-based) at x = x0 + spacing j, alternately on -y
//     (j even) and +y, |y| = clearance + r_j, so every surface is `clearance` from the x axis;
//     `radii` (default the paper's ten) is cycled when `count` is larger.
// Both take an optional obstacle `friction` (default 0, as for listed obstacles).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "engine/model.hpp"
#include "scene/scene_reader.hpp"

namespace snake::io {

/// The most obstacles a field may generate (a guard against typos such as density 1e9).
constexpr long kMaxFieldObstacles = 100000;

/// Expands `spec` (the value of the scene key `path`) into `out`; `model` and `start` give the
/// starting snake for `keep_clear`. Returns false (after reporting every problem) when the
/// spec is invalid or a random field cannot place all its obstacles. Its keys are read and
/// reported as the other sections' are (scene/scene_reader.hpp: "<file>: obstacle_field.density:
/// ...").
bool expand_obstacle_field(const nlohmann::json& spec, const std::string& path, const Model& model,
                           const StartParams& start, std::vector<Obstacle>& out, Errors& err);

}  // namespace snake::io
