// The Simulation facade: a scene's model, state, detector and workspace, stepped as
// `snakesim run` steps them (README.md, "C++ and Python").
#pragma once

#include "sim/simulation.hpp"
