// The resolved scene as JSON (the contract's scene.json): every field of the scene file with
// the value the run used, defaults filled in, angles back in degrees, mesh paths absolute.
// parse_scene() of this JSON gives the same Model, Options and StartParams (to the rounding of
// the degree conversion, about 1e-16 relative).
#pragma once

#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace snake::io {

/// The scene in the scene-file format (README.md, "Scene files"): snake (with start), control,
/// gait, ground (null when there is none), obstacles, terrain, simulation, solver.
nlohmann::json scene_to_json(const Scene& scene);

}  // namespace snake::io
