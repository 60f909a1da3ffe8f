#include "sim/detector.hpp"

#include <algorithm>

#include "engine/contact.hpp"
#include "geometry/brute_force_detector.hpp"
#include "geometry/fcl_factory.hpp"

namespace snake {

const std::vector<std::string>& detector_kinds() {
  static const std::vector<std::string> kinds = {"auto", "fcl", "brute"};
  return kinds;
}

bool is_detector_kind(const std::string& kind) {
  const std::vector<std::string>& k = detector_kinds();
  return std::find(k.begin(), k.end(), kind) != k.end();
}

std::unique_ptr<ObstacleDetector> make_detector(const Model& model, const std::string& kind) {
  if (model.obstacles.empty() && model.terrain.empty()) return nullptr;
  const geometry::ContactWorld world = contact_world(model);
  bool brute = kind == "brute" && model.terrain.empty();
  if (kind == "auto") {
    const bool analytic =
        std::none_of(model.obstacles.begin(), model.obstacles.end(),
                     [](const Obstacle& o) { return o.shape == Obstacle::Shape::Mesh; });
    brute = model.terrain.empty() && analytic && model.obstacles.size() <= kAutoBruteMaxObstacles;
  }
  if (brute) return std::make_unique<geometry::BruteForceDetector>(world);
  return geometry::make_fcl_detector(world);
}

}  // namespace snake
