// The Simulation facade, declared in the public API (include/snakesim/simulation.hpp); its
// implementation is sim/simulation.cpp on sim/driver.hpp.
#pragma once

#include <snakesim/simulation.hpp>
