// snakesim's public C++ API in one include: scenes, the Simulation facade, the engine's plain
// structs (Model, Options, State) and the step. Link snakesim::snakesim (find_package(snakesim)).
#pragma once

#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/runner.hpp"
#include "engine/state.hpp"
#include "engine/stepper.hpp"
#include "io/scene.hpp"
#include "sim/simulation.hpp"
