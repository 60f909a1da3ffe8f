// snakesim's public C++ API in one include: scenes, the Simulation facade, controllers, the
// state and the result types. Link snakesim::snakesim (find_package(snakesim)). Only the
// headers of include/snakesim/ are the API; the few model, state and result headers they
// include from the source folders (engine/, geometry/, scene/, output/contact_row.hpp) are
// installed with them; the engine's internals (the stepper, the solver) are not.
#pragma once

#include <snakesim/controller.hpp>
#include <snakesim/result.hpp>
#include <snakesim/scene.hpp>
#include <snakesim/simulation.hpp>
#include <snakesim/state.hpp>
