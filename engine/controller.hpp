// The control seam: what drives the joints. The stepper asks a Controller once per step, at
// the midpoint t_M = t_A + dt/2 (section VI), for either
//   - joint references (alpha_h,r, alpha_v,r) that the PD law (61)-(62) tracks, with no
//     reference rate (the derivative terms damp the body rates, as in the paper), or
//   - joint torques (tau_h, tau_v) applied as they are through (52)-(54).
// The built-in gaits (engine/gait.hpp: serpenoid waves in both planes, tabulated references)
// are one implementation, GaitController, which the stepper uses when no other is plugged in.
//
// Plugging in your own (a program that links the engine):
//   struct Hold : snake::Controller {
//     void command(const snake::ControlInput& in, snake::JointCommand* out) override {
//       for (int j = 0; j < in.model.n - 1; ++j) out[j] = {0.2, 0.0};  // rad
//     }
//   };
//   Hold hold;
//   snake::step(model, opt, dt, detector, state, ws, report, {&hold});  // step() by step()
//   snake::run(model, opt, state, detector, observers, nullptr, &hold);  // or a whole run
// Rules: command() is called from inside the step and must not allocate or throw; it gets the
// midpoint poses and the step's start velocities (read-only) and writes n - 1 commands, joint j
// between links j and j+1 (0-based; joint j+1 in outputs). It may keep state of its own (it is
// called exactly once per step, in order of time).
#pragma once

#include <Eigen/Core>

#include "engine/kinematics.hpp"
#include "engine/model.hpp"

namespace snake {

/// One joint's command: references [rad] or torques [N m], by Controller::kind().
struct JointCommand {
  double h = 0.0;  // alpha_h,r or tau_h: about e_y^Bi, bends the snake in its plane
  double v = 0.0;  // alpha_v,r or tau_v: about e_x^B(i+1), lifts it
};

/// What a controller sees at a step's midpoint.
struct ControlInput {
  const Model& model;
  double t;                  // t_M = t_A + dt/2 [s]
  const LinkPose* P;         // n link poses at q_M
  const Eigen::VectorXd& u;  // 6n velocities at t_A (v in I, omega in B_i)
};

class Controller {
 public:
  enum class Kind {
    References,  // JointCommand = (alpha_h,r, alpha_v,r), tracked by the PD law (61)-(62)
    Torques,     // JointCommand = (tau_h, tau_v), applied directly (no PD law)
  };
  virtual ~Controller() = default;
  virtual Kind kind() const { return Kind::References; }
  /// Writes model.n - 1 commands into out. Called once per step; must not allocate.
  virtual void command(const ControlInput& in, JointCommand* out) = 0;
};

/// The built-in gaits of GaitParams (the model's `gait`): references at t_M.
class GaitController final : public Controller {
 public:
  void command(const ControlInput& in, JointCommand* out) override;
};

}  // namespace snake
