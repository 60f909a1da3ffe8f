// The Moreau midpoint time-step of section VI, as named stages in this order (stepper.cpp has
// one function per stage, engine/stage_clock.hpp times them under the same numbers):
//   1. midpoint         q_M = q_A + dt/2 F(q_A) u_A
//   2. smooth forces    h_M = h(q_M, u_A), tau_C(q_M, u_A, t_M), u_free = u_A + M^-1 (h_M + tau_C)
//   dt
//   3. joints           W_J at q_M, A = W_J^T M^-1 W_J (block tridiagonal), factored in O(n);
//                       u_free made joint-consistent (u_free,J); with implicit damping also
//                       the PD damping at that velocity (engine/joint_damping.hpp)
//   4. contacts         gaps at q_M, active sets I (ground) and H (obstacles): g <= activation_tol
//                       or about to close (predictive), their force directions W_N, W_T, W_H
//                       (engine/force_directions.hpp, from the contacts' geometry)
//   5. contact problem  gamma = G Lambda + c with G = W^T M_J^-1 W, c = W^T u_free,J, M_J^-1 the
//                       inverse mass on the joint-consistent velocities; solve the prox
//                       equations (60) for Lambda, in O(n) on the chain (ChainDelassus)
//   6. velocities       u_E = u_free + M^-1 (W Lambda + W_J Lambda_J), W_J^T u_E = 0
//   7. end point        q_E = q_M + dt/2 F(q_M) u_E, p normalised, joints projected onto g_J = 0
// They work on three structs: StepOutput (what a step leaves for events, outputs and the
// renderer), WarmStartStore (what it keeps for the next step) and StepScratch (nothing else
// reads it).
// Impacts need no special code: the inelastic impact law (57) is the same equation on gamma^+.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/chain_delassus.hpp"
#include "engine/contact.hpp"
#include "engine/controller.hpp"
#include "engine/force_directions.hpp"
#include "engine/joint_damping.hpp"
#include "engine/joint_system.hpp"
#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/solver.hpp"
#include "engine/stage_clock.hpp"
#include "engine/state.hpp"

namespace snake {

/// The documented output of a step: what events, outputs, the ledger and the renderer read
/// after step() returns (valid until the next step).
struct StepOutput {
  Eigen::VectorXd u_A;                 // 6n, the velocities at the step start
  Eigen::VectorXd q_M;                 // 7n, the midpoint
  std::vector<LinkPose> P_M;           // n poses at q_M, where the contacts below are
  std::vector<ContactPoint> active;    // the active set I and H at q_M, ground first
  std::vector<ForceDirections> W;      // the force directions of each active contact at q_M
  std::vector<ContactKey> active_key;  // key of each active contact (see contact_key)
  std::vector<ContactRows> rows;       // their rows in Lambda
  int m = 0;                           // rows of the contact problem
  Eigen::VectorXd Lambda, gamma;       // head(m): contact impulses [N s], velocities [m/s]
  std::vector<ContactForce> forces;    // contact forces of the step (Lambda / dt), for display
  // What the controller said at the midpoint (n-1) and the joint torques (tau_h, tau_v) it led
  // to [N m]; StepReport points into these.
  std::vector<JointCommand> joint_command;
  std::vector<JointCommand> joint_torque;
  Controller::Kind joint_command_kind = Controller::Kind::References;
  Eigen::VectorXd u_E;                     // 6n, the velocities at the step end
  std::vector<LinkPose> P_E;               // n poses at q_E
  std::vector<ContactPoint> candidates_E;  // the candidate pairs' contacts at q_E (diagnostics)
};

/// What a step keeps for the next one: the impulses of its contacts, the warm start of the
/// next solve. The ground sphere contacts (keys 0..2n-1) by key; every other contact
/// (obstacles, terrain) in a list sorted by key, so memory and time do not grow with the
/// number of obstacles or terrain triangles.
struct WarmStartStore {
  struct Entry {
    ContactKey key = 0;
    double Lambda[3] = {0.0, 0.0, 0.0};
  };
  Eigen::VectorXd Lambda_prev;         // 3 per ground key
  std::vector<long> Lambda_prev_step;  // step number that wrote each ground key (-1: never)
  std::vector<Entry> warm, warm_next;  // the other contacts of the previous step, by key
  long step_count = 0;                 // steps taken with this store
  int n_ground_keys = 0;               // 2n
};

/// Pure scratch of one step, by the stage that fills it: nothing here is read after the step.
struct StepScratch {
  // 2. smooth forces and control
  Eigen::VectorXd h_M, tau_C;  // 6n [N, N m]
  Eigen::VectorXd u_free;      // 6n, u_A + M^-1 (h_M + tau_C) dt (then joint-consistent)
  // 3. joints
  JointSystem joints;         // W_J (40), (42) and the factor of W_J^T M^-1 W_J
  Eigen::VectorXd joint_rhs;  // 4(n-1)
  Eigen::VectorXd Lambda_J;   // 4(n-1)
  JointDamping damping;       // the implicit damping's soft joint rows (implicit_damping only)
  // 4. contacts
  std::vector<ContactPoint> ground_candidates;  // ground sphere contacts at q_M not active at 4.
  std::vector<ContactPoint> candidates;         // obstacle and terrain contacts within the margin
  std::vector<ForceDirections> ground_W, candidate_W;  // their force directions
  std::vector<char> is_active;                         // by ground key: in this step's active set
  std::vector<int> link_contacts;                      // n: active contacts per link (the limit)
  // 5. contact problem
  std::vector<double> gap_offset;  // g / dt per active contact, 0 when resting (predictive only)
  ChainDelassus delassus;          // gamma = G Lambda + c on the chain
  ProxSolver solver;
  int row_capacity = 0;
  // 7. end point
  Eigen::VectorXd delta;  // 6n, joint projection displacement
};

/// Everything step() works on, as three parts (composition: each stage takes only the parts it
/// reads or writes), sized once for a model: a step allocates nothing unless the number of
/// active contacts exceeds every earlier step's.
struct Workspace {
  explicit Workspace(const Model& model);

  StepOutput out;       // what the step leaves for events, outputs, the ledger, the renderer
  WarmStartStore warm;  // what it keeps for the next step
  StepScratch scratch;  // read by nothing after the step
};

/// What a step calls out to, apart from its data (none owned; null: the default).
struct StepHooks {
  Controller* controller = nullptr;   // asked at t_M; null: the model's gait (GaitController)
  StageTimes* stage_times = nullptr;  // set to time the stages (benchmarks)
};

// Contact keys (contact_key, is_ground_key, pair_key): geometry/contact_point.hpp.

/// The most active contacts one link may have in a step. The local solve of a link's contacts
/// is cubic in their number (2,000 contacts took 15 s and 5,000 took 5.3 GB a step); a real
/// scene has a handful (a link on a box face: 3; in rubble or on a fine mesh: a few dozen).
/// A step that finds more stops before its contact problem (StepReport::contact_limit_link)
/// and the run ends with StopReason::ContactLimit (README, "Reliability: what is guaranteed").
constexpr int kMaxContactsPerLink = 256;

/// Advances `state` by one step of length dt (section VI). `detector` may be null when the
/// model has no obstacles.
void step(const Model& model, const StepOptions& opt, double dt, ObstacleDetector* detector,
          State& state, Workspace& ws, StepReport& report, const StepHooks& hooks = {});

/// Projects q onto the joint manifold g_J(q) = 0 with mass-weighted Gauss-Newton iterations
/// (displacement M^-1 W_J lambda); velocities are untouched. Leaves the poses at the result in
/// P_E (n). Returns the final max |g_J|.
double project_joints(const Model& model, int iterations, Eigen::VectorXd& q,
                      std::vector<LinkPose>& P_E, StepScratch& s);

}  // namespace snake
