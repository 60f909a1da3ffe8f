// Scene files (JSON; the keys are listed in README.md, "Scene files"): the model, the options
// and the start of a run.
#pragma once

#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <set>
#include <string>
#include <vector>

#include "engine/model.hpp"
#include "engine/options.hpp"

namespace snake::io {

struct Scene {
  Model model;
  Options options;
  StartParams start;
  std::string path;  // the file it came from ("" when parsed from text)
  // `external_controller.name` of a run folder's scene.json when an external controller (a
  // Python snakesim.Controller) drove the joints ("" otherwise): the scene's gait does not
  // repeat that run, and the loader warns so.
  std::string external_controller;
};

struct SceneLoad {
  bool ok = false;
  Scene scene;
  // One line per problem: "<file>: <field>: <message>", e.g.
  // "scene.json: snake.radius: must be > 0". Field paths are dotted, arrays as obstacles[2].
  std::vector<std::string> errors;
  // Warnings (the scene is valid but likely not what was meant): same "<file>: <field>: "
  // form. `snakesim validate` prints them; they do not make `ok` false.
  std::vector<std::string> warnings;
  // Every scene key the loader looked up, present or not, as a dotted path with array indices
  // written [] ("obstacles[].radius"): the loader's own table of keys. A key read only under
  // a choice (an obstacle shape, a gait type) appears when the scene makes that choice.
  // tests/io_scene_keys_test.cpp checks README.md's field tables against it.
  std::set<std::string> keys;
};

/// Reads and validates a scene file. Every field has the paper's value as default except
/// `obstacles` (none) and `start` (origin, heading 0, at rest). Unknown fields are errors.
/// `ground` absent, or an object, is the paper's ground (z = 0, friction 0.05 unless given);
/// `null` means no ground at all (contract). *_deg keys are converted to radians. Mesh obstacles
/// are loaded (relative paths against the scene file's folder) into
/// Obstacle::mesh_vertices/triangles. Every problem found is reported, not only the first;
/// file-level problems have no field:
/// "<file>: cannot open file", "<file>: empty file",
/// "<file>: line L, column C: invalid JSON: <parser message>",
/// "<file>: the scene must be a JSON object". A snake starting below the ground or inside an
/// obstacle is an error ("snake.start.height: ...", "obstacles[J].center: ...", J 0-based).
SceneLoad load_scene(const std::string& path);
/// The same from text; `name` is used in messages, `base_dir` resolves relative mesh paths.
SceneLoad parse_scene(const std::string& text, const std::string& name,
                      const std::string& base_dir);

/// An edit of the parsed JSON before it is read (e.g. the --set overrides of
/// scene/scene_override.hpp); it may add error lines, and the scene is read and validated after it.
using SceneEdit = std::function<void(nlohmann::json& root, std::vector<std::string>& errors)>;
SceneLoad parse_scene(const std::string& text, const std::string& name, const std::string& base_dir,
                      const SceneEdit& edit);
SceneLoad load_scene(const std::string& path, const SceneEdit& edit);

/// The largest time step at which the PD joint control (61)-(62) is stable, applied as the
/// stepper applies it (at q_M with the velocities u_A): for the fastest mode of the chain,
/// the solution of c dt + w2 dt^2 / 2 = 2 with c = 2 K_d / Theta_1, w2 = 4 K_p / Theta_1,
/// the smaller of the horizontal and the vertical joints. The paper's snake: 2.16 ms (runs
/// blow up from ~2.5 ms). Scenes with dt above it get a warning.
double pd_stability_dt(const Model& model);

/// The warnings of a valid scene (SceneLoad::warnings): friction below the slope of a tilted
/// gravity, dt above pd_stability_dt. Call again after overriding dt on the command line.
std::vector<std::string> scene_warnings(const Scene& scene, const std::string& name);

}  // namespace snake::io
