// A scene (README.md, "Scene files"): io::Scene with its Model, Options and start, and
// load_scene_or_throw (snakesim/simulation.hpp) to read one.
#pragma once

#include "scene/scene.hpp"
