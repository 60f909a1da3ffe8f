// snakesim's public C++ API in one include: scenes, the Simulation facade, controllers, the
// state and the result types. Link snakesim::snakesim (find_package(snakesim)). Only the
// headers of include/snakesim/ are the API; what they include from the source folders is
// installed with them but is the implementation.
#pragma once

#include <snakesim/controller.hpp>
#include <snakesim/result.hpp>
#include <snakesim/scene.hpp>
#include <snakesim/simulation.hpp>
#include <snakesim/state.hpp>
