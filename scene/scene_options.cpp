// The scene's simulation and solver sections: the Options of a run (time span, output rate,
// event and stop thresholds, stepper extras; the prox parameters and iteration limits of
// section VI).
#include "scene/scene_sections.hpp"

namespace snake::io {

void read_simulation(ObjectReader& top, Options& opt, Model& model) {
  ObjectReader s = top.object("simulation");
  const bool duration_ok = s.number("duration", opt.run.duration, Bound::Positive);
  const bool dt_ok = s.number("dt", opt.step.dt, Bound::Positive);
  if (duration_ok && dt_ok && opt.step.dt > opt.run.duration)
    s.fail("dt", "must be <= simulation.duration");
  s.number("sample_rate", opt.run.sample_rate, Bound::Positive);
  s.vector<3>("gravity", model.gravity);
  s.number("activation_tol", opt.step.activation_tol, Bound::NonNegative);
  s.boolean("predictive_contacts", opt.step.predictive_contacts);
  s.number("max_correction_speed", opt.step.max_correction_speed, Bound::Positive);
  s.number("contact_slop", opt.step.contact_slop, Bound::NonNegative);
  s.boolean("joint_projection", opt.step.joint_projection);
  s.integer("joint_projection_iterations", opt.step.joint_projection_iterations, 0);
  s.number("obstacle_margin", opt.step.obstacle_margin, Bound::NonNegative);
  s.number("terrain_margin", opt.step.terrain_margin, Bound::NonNegative);
  s.number("stick_velocity", opt.run.stick_velocity, Bound::Positive);
  s.number("impact_velocity", opt.run.impact_velocity, Bound::Positive);
  s.integer("stop_unconverged_steps", opt.run.stop_unconverged_steps, 1);
  s.number("stop_joint_gap", opt.run.stop_joint_gap, Bound::Positive);
  s.number("stop_penetration", opt.run.stop_penetration, Bound::Positive);
  s.finish();
}

void read_solver(ObjectReader& top, StepOptions& opt) {
  ObjectReader s = top.object("solver");
  s.number("r_N", opt.r_N, Bound::Positive);
  s.number("r_H", opt.r_H, Bound::Positive);
  s.number("r_T", opt.r_T, Bound::Positive);
  s.number("tolerance", opt.tolerance, Bound::Positive);
  s.integer("max_iterations", opt.max_iterations, 1);
  s.integer("max_fallback_iterations", opt.max_fallback_iterations, 0);
  std::string point;
  bool present = false;
  if (s.string("friction_point", point, &present) && present) {
    if (point == "sphere_centre") {
      opt.friction_point = FrictionPoint::SphereCentre;
    } else if (point == "contact_point") {
      opt.friction_point = FrictionPoint::ContactPoint;
    } else {
      s.fail("friction_point", "unknown friction point " + in_quotes(point) +
                                   " (expected sphere_centre, contact_point)");
    }
  }
  s.finish();
}

}  // namespace snake::io
