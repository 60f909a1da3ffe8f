// A stepping harness of the engine tests: a model, options and state stepped with the FCL
// detector (when there are obstacles or terrain), counting unconverged steps and the deepest
// penetration. Header-only.
#pragma once

#include <cmath>
#include <memory>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"

namespace snake::test {

struct Sim {
  Model model;
  StepOptions opt;
  State s;
  std::unique_ptr<geometry::FclDetector> det;
  std::unique_ptr<Workspace> ws;
  StepReport rep;
  double max_pen = 0.0;
  long unconverged = 0;
  /// Builds the detector and the workspace: after model is set, before the first step.
  void init() {
    if (!model.terrain.empty() || !model.obstacles.empty())
      det = std::make_unique<geometry::FclDetector>(contact_world(model));
    ws = std::make_unique<Workspace>(model);
  }
  void step_once() {
    step(model, opt, opt.dt, det.get(), s, *ws, rep);
    if (std::isfinite(rep.min_gap)) max_pen = std::max(max_pen, -rep.min_gap);
    if (!rep.converged) ++unconverged;
  }
  /// T seconds of steps of opt.dt.
  void run(double T) {
    const long n = std::lround(T / opt.dt);
    for (long k = 0; k < n; ++k) step_once();
  }
  Vec3 cg() const { return center_of_gravity(model, s.q); }
};

}  // namespace snake::test
