// Sweep files (README.md, "Sweeps"): a base scene, fixed overrides, axes over scene
// keys (grid or random), repeats from seeded perturbed starts. A SweepPlan is the expanded
// sweep: every case's axis values, and the resolved sweep.json that the output folder keeps.
//
//   { "scene": "paper.json", "set": { "simulation.duration": 10 },
//     "axes": { "gait.amplitude_deg": [20, 30, 40],
//               "ground.friction": { "from": 0.02, "to": 0.2, "steps": 4, "log": true } },
//     "mode": "grid", "samples": 0, "seed": 1,
//     "repeats": 3, "perturb": { "position_m": 1e-3, "heading_deg": 0.1 } }
//
// `scene` is relative to the sweep file. Grid: every combination, the first axis varying
// slowest; a range gives `steps` values from `from` to `to` (geometric with `log`). Random:
// `samples` points, each axis uniform in its range (log-uniform with `log`) or one of its
// listed values, drawn from `seed`. Repeat 0 starts as the scene says; repeat r >= 1 moves
// the start by (dx, dy) uniform in [-position_m, position_m]^2 and turns the heading by a
// uniform [-heading_deg, heading_deg]: the same perturbations for every case (drawn from
// `seed` and r), so cases are compared from the same starts. With "obstacle_seed": true,
// repeat r also adds r to `obstacle_field.seed`: a new random field for every repeat.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "scene/scene_override.hpp"

namespace snake::io {

struct SweepPlan {
  std::string sweep_path;                       // as given
  std::string scene_path;                       // absolute, normalised
  std::string scene_text;                       // the base scene file's text
  std::vector<SceneOverride> set;               // the file's `set`, then the command line's --set
  std::vector<std::string> axes;                // axis keys, in the file's order
  std::vector<std::vector<std::string>> cases;  // per case, the JSON text of each axis value
  int repeats = 1;
  double perturb_position = 1e-3;      // [m]
  double perturb_heading_deg = 0.1;    // [deg]
  bool perturb_obstacle_seed = false;  // repeat r also adds r to obstacle_field.seed
  std::uint64_t seed = 1;
  std::string mode = "grid";
  std::string resolved_json;  // the resolved sweep.json (text, 2-space indent)

  long jobs() const { return static_cast<long>(cases.size()) * repeats; }
};

/// The most cases a sweep may have (a guard against typos such as steps 1e9).
constexpr long kMaxSweepCases = 1000000;
/// The most runs (cases x repeats) a sweep may have: each keeps a row in memory and in
/// results.csv (1e6 x 10000 repeats allocated until bad_alloc before).
constexpr long kMaxSweepRuns = 1000000;

/// Reads and checks a sweep file; `cli_set` (from --set) are applied after the file's `set`.
/// Problems are lines "<sweep file>: <field>: <message>" (or "--set ...").
bool load_sweep(const std::string& path, const std::vector<SceneOverride>& cli_set, SweepPlan& plan,
                std::vector<std::string>& errors);

/// Why two resolved sweep.json texts differ, for the refusal of a resume: "the scene file's
/// content changed since (scene_fnv1a64 X, now Y)", "scene: A, now B", "set differs", ...
/// (every top-level key that differs, in the order of `now`).
/// The base scene (file + set) must be valid, and every axis must name a scene field: false with
/// the messages in `errors`.
bool check_sweep_axes(const SweepPlan& plan, std::vector<std::string>& errors);

std::string sweep_difference(const std::string& before, const std::string& now);

/// The scene of one case and repeat: the base scene with the set, the case's axis values and
/// the repeat's perturbation applied, validated like a scene file (errors name `--set KEY`
/// for the set and "axes.KEY" for axis values).
SceneLoad case_scene(const SweepPlan& plan, long case_index, int repeat);

/// The start perturbation of repeat r: (dx [m], dy [m], dheading [deg]); zero for r = 0.
void perturbation(const SweepPlan& plan, int repeat, double& dx, double& dy, double& dheading_deg);

/// A CSV cell for an axis value (JSON text): numbers in the shortest form that reads back as
/// the same double (0.6, 1e-05), strings as they are, anything
/// else as compact JSON; quoted when it holds a comma, quote or line break.
std::string axis_cell(const std::string& value_json);

}  // namespace snake::io
