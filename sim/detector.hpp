// The obstacle detector a scene needs, shared by `snakesim run`/`sweep` (apps/) and the
// Simulation facade (sim/simulation.hpp), so that both detect contacts alike.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/contact.hpp"
#include "engine/model.hpp"

namespace snake {

/// The most obstacles for which `auto` takes the brute-force detector: below it every pair
/// costs less than FCL's tree (callgrind, paper.json's 10 cylinders: 150.3k against 148.9k
/// instructions a step, and 21M fewer instructions to start, FCL's libraries not loaded;
/// dense_field.json's 120: 175k against 150k a step).
constexpr std::size_t kAutoBruteMaxObstacles = 16;

/// The detector kinds, as `--detector` and Simulation take them: "auto", "fcl", "brute".
const std::vector<std::string>& detector_kinds();
/// Whether `kind` is one of detector_kinds().
bool is_detector_kind(const std::string& kind);

/// None without obstacles and terrain; otherwise by `kind`:
///  - "fcl": FCL's broad phase (geometry/fcl_detector.hpp; its plugin is loaded on first use);
///  - "brute": every link-obstacle pair (cylinders and boxes only; terrain always goes through
///    FCL, and mesh obstacles throw std::invalid_argument);
///  - "auto" (the default): brute for at most kAutoBruteMaxObstacles cylinders and boxes and no
///    terrain, FCL otherwise.
/// Both find the same contacts in the same order (link-major, obstacle-minor), so the choice
/// changes no output byte, only the time.
std::unique_ptr<ObstacleDetector> make_detector(const Model& model, const std::string& kind);

}  // namespace snake
