#include "sim/detector.hpp"

#include "engine/contact.hpp"
#include "geometry/brute_force_detector.hpp"
#include "geometry/fcl_factory.hpp"

namespace snake {

std::unique_ptr<ObstacleDetector> make_detector(const Model& model, const std::string& kind) {
  if (model.obstacles.empty() && model.terrain.empty()) return nullptr;
  const geometry::ContactWorld world = contact_world(model);
  if (kind == "brute" && model.terrain.empty())
    return std::make_unique<geometry::BruteForceDetector>(world);
  return geometry::make_fcl_detector(world);
}

}  // namespace snake
