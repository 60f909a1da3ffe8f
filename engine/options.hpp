// The options of a run: StepOptions, what one Moreau step reads (time step, solver and stepper
// settings, section VI), and RunOptions, what the run loop reads around the steps (time span,
// sample rate, event thresholds, stop limits). A scene holds both in Options.
#pragma once

namespace snake {

/// Which point's velocity the ground friction acts on.
enum class FrictionPoint {
  SphereCentre,  // eqs. (35)-(36): the paper's model, rolling about the axis is free
  ContactPoint,  // the point of the sphere touching the ground (adds omega x (-L_SC e_z^I))
};

/// What step() (engine/stepper.hpp) and the solver read.
struct StepOptions {
  double dt = 1e-3;                    // time step Delta t [s]
  double r_N = 2.0;                    // prox parameter, ground normal law (60) [kg, > 0]
  double r_H = 2.0;                    // prox parameter, obstacle normal law (60) [kg]
  double r_T = 0.5;                    // prox parameter, friction law (60) [kg]
  double tolerance = 1e-10;            // max-norm residual of the prox equations (60) [N s]
  int max_iterations = 100;            // Newton iterations before the fallback takes over [-]
  int max_fallback_iterations = 5000;  // Gauss-Seidel sweeps + proximal-stage iterations [-]
  // Chord steps: once a full Newton step converged quadratically and no contact changed mode,
  // the next step solves with the same factored Newton matrix (about a third of the cost); it
  // is taken only if it cuts the residual tenfold. The answer meets the same tolerance.
  bool chord_steps = true;
  // A contact is in the active set when g(q_M) <= activation_tol. A small positive value keeps
  // resting contacts from flickering (a gap that rounds to +1e-17 would be inactive) [m].
  double activation_tol = 1e-9;
  // Predictive contacts (beyond the paper; on by default): a contact is also active when its
  // free approach would close the gap before the next step's midpoint,
  // g(q_M) + dt min(0, w_N^T u_free) <= activation_tol (and, after the solve, when u_E would),
  // and its normal law (56)/(57) acts on gamma_N + g(q_M) / dt: an approach may close the gap
  // by the next midpoint q_M + dt u_E but not beyond, and a penetration (from the curvature of
  // the surfaces over a step) is removed within a step instead of persisting. Impacts end
  // touching instead of up to v dt deep (the paper's activation misses a gap just above 0 at
  // q_M; q_E and the next midpoint then travel v dt/2 each before the impact law acts). Off: the
  // paper's activation g(q_M) <= activation_tol with the law on gamma_N.
  bool predictive_contacts = true;
  // The largest separating speed the removal of an existing penetration may add in a step
  // (predictive contacts): the normal law acts on gamma_N + max(g / dt, -max_correction_speed),
  // so a link found 5 mm deep (a coarse step, a box corner) is pushed out at this speed over
  // several steps instead of leaving at 5 m/s. Like the push-out speed of Box2D's soft step,
  // small: 0.1 m/s gives a 7 kg link at most 0.035 J and a hop of 0.5 mm; the paper scene's
  // penetrations (~1e-6 m, 1e-3 m/s to remove) are far below it and unchanged [m/s].
  double max_correction_speed = 0.1;
  // Resting band (predictive contacts): a contact whose gap is within this of 0, either side,
  // counts as touching and gets no gap correction: its law acts on gamma_N, as the paper's.
  // Without it, the tiny gaps of resting contacts (~1e-7 m, from the curvature of the motion
  // over a step) ask redundant contacts (a flat snake: 2n ground contacts, n + 1 vertical
  // freedoms; a link on two terrain triangles) for normal velocities no rigid motion has; the
  // prox equations then have no solution with all of them active, and Newton stalls. Like
  // Box2D's linear slop (5 mm there, for metre-sized bodies), scaled to this model: a resting
  // contact may sit up to 5e-6 m deep or above its surface [m].
  double contact_slop = 5e-6;
  // Candidate margin for obstacle contacts: pairs farther apart than this are skipped. It
  // must exceed the largest relative speed times dt; the stepper widens it when needed [m].
  double obstacle_margin = 0.05;
  // Candidate margin for terrain contacts, widened like obstacle_margin to twice the fastest
  // point's travel in a step, and never above obstacle_margin. Smaller than the obstacles': a
  // contact farther than that travel cannot become active in the step (the contacts kept
  // within it do not depend on farther ones, geometry/terrain_contact.hpp), and 5 cm of a
  // rubble field is ~150 triangles a link (docs/measurements.md) [m].
  double terrain_margin = 0.005;
  // Evaluate the gyroscopic term -omega~ Theta omega at a predicted midpoint rate (second order)
  // rather than at omega_A (first order: a free spinning link's energy drifts ~3e-3 in 1 s).
  bool gyroscopic_predictor = false;
  bool joint_projection = true;         // project q_E back onto g_J = 0 after each step
  int joint_projection_iterations = 3;  // Gauss-Newton iterations of that projection [-]
  FrictionPoint friction_point = FrictionPoint::SphereCentre;
};

/// What the run loop (engine/runner.hpp), the event tracker, the ledger and the stop checks read.
struct RunOptions {
  double duration = 20.0;      // the run ends at t = duration (absolute, not t_start + it) [s]
  double sample_rate = 100.0;  // output samples per second [Hz]
  // |gamma_T| below this counts as stick, gamma_N below it as closed (events, ledger) [m/s]
  double stick_velocity = 1e-6;
  double impact_velocity = 1e-2;  // closing with gamma_N below -this counts as impact [m/s]
  // A run stops (and says why) when any of these is exceeded:
  int stop_unconverged_steps = 200;  // unconverged solver steps in a row [-]
  double stop_joint_gap = 1e-2;      // max |g_J| at a step end [m]
  double stop_penetration = 5e-2;    // max penetration depth at a step end [m]
};

/// Both halves, as a scene file gives them (the `simulation` and `solver` sections).
struct Options {
  StepOptions step;
  RunOptions run;
};

}  // namespace snake
