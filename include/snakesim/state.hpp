// The plain structs of a simulation: Model (parameters), Options (numerics: the StepOptions of
// a step and the RunOptions of the run loop), State (t, q, u).
#pragma once

#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/state.hpp"
