#include "geometry/fcl_factory.hpp"

#include "geometry/fcl_detector.hpp"

namespace snake::geometry {

std::unique_ptr<ObstacleDetector> make_fcl_detector(const ContactWorld& world) {
  return std::make_unique<FclDetector>(world);
}

}  // namespace snake::geometry
