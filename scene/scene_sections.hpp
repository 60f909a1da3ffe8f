// The sections of a scene file, each read by its own function (scene/scene.cpp calls them in the
// file's order). Each reads its keys with an ObjectReader, reports every problem through
// `err`, and leaves the defaults of the fields that are absent.
#pragma once

#include <vector>

#include "scene/scene.hpp"
#include "scene/scene_reader.hpp"

namespace snake::io {

/// snake: the links' geometry and inertia (a number each, or one per link), and the start.
/// Returns whether the geometry and the start are valid (the start-overlap check needs them).
bool read_snake(ObjectReader& top, Model& model, StartParams& start);  // scene/scene_snake.cpp

/// Reports every obstacle (`valid` ones only) whose footprint comes closer than L_SC,i to some
/// link's axis at the start (scene/scene_snake.cpp).
void check_start_overlap(const Model& model, const StartParams& start,
                         const std::vector<bool>& valid, Errors& err);

/// control: the PD gains of (61)-(62) (scene/scene_gait.cpp).
void read_control(ObjectReader& top, ControlParams& control);

/// gait: (63) and the vertical wave, or a table (scene/gait_table.hpp); `n` links
/// (scene/scene_gait.cpp).
void read_gait(ObjectReader& top, const std::string& base_dir, int n, Errors& err,
               GaitParams& gait);

/// ground: absent, the paper's plane z = 0 with mu_T = 0.05; null, no ground
/// (scene/scene_ground.cpp).
void read_ground(ObjectReader& top, Errors& err, Model& model);

/// simulation and solver: the Options of a run (scene/scene_options.cpp). simulation holds
/// both halves (the time span and event and stop thresholds of RunOptions, the time step and
/// stepper settings of StepOptions); simulation.gravity goes to the model; solver is all
/// StepOptions.
void read_simulation(ObjectReader& top, Options& opt, Model& model);
void read_solver(ObjectReader& top, StepOptions& opt);

/// obstacles, then obstacle_field's generated cylinders (it needs the snake's start, only read
/// when `geometry_ok`), then terrain (scene/scene_obstacles.cpp). Returns, per obstacle, whether it
/// is valid (invalid ones stay in the list so that index j is the file's index).
std::vector<bool> read_obstacles(ObjectReader& top, const std::string& base_dir, bool geometry_ok,
                                 const StartParams& start, Errors& err, Model& model);
void read_terrain_section(ObjectReader& top, const std::string& base_dir, Errors& err,
                          Model& model);

}  // namespace snake::io
