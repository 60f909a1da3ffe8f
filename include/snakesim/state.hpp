// The plain structs of a simulation: Model (parameters), Options (numerics), State (t, q, u).
#pragma once

#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/state.hpp"
