// snakesim_fcl.so's entry point (geometry/fcl_factory.hpp).
#include "geometry/fcl_detector.hpp"
#include "geometry/fcl_factory.hpp"

extern "C" __attribute__((visibility("default"))) snake::ObstacleDetector* snakesim_fcl_detector_v1(
    const snake::geometry::ContactWorld& world) {
  return new snake::geometry::FclDetector(world);
}
