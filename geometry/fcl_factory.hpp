// FCL's detector made behind one function, so that the command line can take it from the
// plugin snakesim_fcl.so (base/plugin.hpp) and load FCL only for a scene with obstacles or
// terrain: geometry/fcl_factory.cpp makes it directly (linked into the libraries, the tests
// and snakesim::snakesim), sim/fcl_lazy.cpp through the plugin (the command line).
#pragma once

#include <memory>

#include "geometry/detector.hpp"

namespace snake::geometry {

/// A FclDetector (geometry/fcl_detector.hpp) over `world`. The lazy variant throws
/// std::runtime_error when the plugin cannot be loaded.
std::unique_ptr<ObstacleDetector> make_fcl_detector(const ContactWorld& world);

}  // namespace snake::geometry

/// The plugin's one entry point: a new FclDetector, owned by the caller.
extern "C" snake::ObstacleDetector* snakesim_fcl_detector_v1(
    const snake::geometry::ContactWorld& world);
