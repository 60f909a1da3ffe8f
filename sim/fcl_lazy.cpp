// geometry/fcl_factory.hpp for the command line: FCL's detector from the plugin snakesim_fcl.so,
// loaded with the first scene that has obstacles or terrain.
#include <stdexcept>

#include "base/plugin.hpp"
#include "geometry/fcl_factory.hpp"

namespace snake::geometry {

std::unique_ptr<ObstacleDetector> make_fcl_detector(const ContactWorld& world) {
  std::string error;
  void* entry = io::plugin_symbol("fcl", "snakesim_fcl_detector_v1", error);
  if (entry == nullptr) throw std::runtime_error(error);
  return std::unique_ptr<ObstacleDetector>(
      reinterpret_cast<decltype(&snakesim_fcl_detector_v1)>(entry)(world));
}

}  // namespace snake::geometry
