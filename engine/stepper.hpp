// The Moreau midpoint time-step of section VI, as a short list of named stages:
//   1. midpoint         q_M = q_A + dt/2 F(q_A) u_A
//   2. smooth forces    h_M = h(q_M, u_A), tau_C(q_M, u_A, t_M), u_free = u_A + M^-1 (h_M + tau_C) dt
//   3. contacts         gaps at q_M, active sets I (ground) and H (obstacles): g <= activation_tol,
//                       their force directions W_N, W_T, W_H
//   4. joints           W_J at q_M, A = W_J^T M^-1 W_J (block tridiagonal), factored in O(n)
//   5. contact problem  gamma = G Lambda + c with G = W^T M_J^-1 W, c = W^T u_free,J, M_J^-1 the
//                       inverse mass on the joint-consistent velocities; solve the prox
//                       equations (60) for Lambda, in O(n) on the chain (ChainDelassus)
//   6. velocities       u_E = u_free + M^-1 (W Lambda + W_J Lambda_J), W_J^T u_E = 0
//   7. end point        q_E = q_M + dt/2 F(q_M) u_E, p normalised, joints projected onto g_J = 0
// Impacts need no special code: the inelastic impact law (57) is the same equation on gamma^+.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/contact.hpp"
#include "engine/controller.hpp"
#include "engine/chain_delassus.hpp"
#include "engine/joint_system.hpp"
#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/solver.hpp"
#include "engine/stage_clock.hpp"
#include "engine/state.hpp"

namespace snake {

/// Scratch of one step, grouped by the stage that fills it. Sized once for a model; a step
/// allocates nothing unless the number of active contacts exceeds every earlier step's.
struct Workspace {
  explicit Workspace(const Model& model);

  // 1. midpoint
  Eigen::VectorXd q_M;             // 7n
  std::vector<LinkPose> P_M;       // n poses at q_M
  // 2. smooth forces and control
  // The controller asked at t_M: ws.controller if set (not owned), else the model's gait.
  Controller* controller = nullptr;
  GaitController gait_controller;
  std::vector<JointCommand> joint_command;  // n-1: what the controller said in the last step
  std::vector<JointCommand> joint_torque;   // n-1: (tau_h, tau_v) applied in the last step [N m]
  Controller::Kind joint_command_kind = Controller::Kind::References;
  Eigen::VectorXd h_M, tau_C;      // 6n [N, N m]
  Eigen::VectorXd u_free;          // 6n, u_A + M^-1 (h_M + tau_C) dt
  // 4. contacts
  std::vector<ContactPoint> ground_candidates;  // ground sphere contacts at q_M that may be active
  std::vector<ContactPoint> candidates;  // obstacle contacts within the margin at q_M
  std::vector<ContactPoint> candidates_E;  // the same pairs' contacts at q_E (diagnostics)
  std::vector<ContactPoint> active;      // the active set I and H, ground first
  std::vector<ContactKey> active_key;    // key of each active contact (see contact_key)
  std::vector<ContactRows> rows;         // their rows in Lambda
  // g / dt per active contact, 0 where |g| <= activation_tol (predictive contacts only)
  std::vector<double> gap_offset;
  int m = 0;                             // rows of the contact problem
  // 3. joints
  JointSystem joints;                    // W_J (40), (42) and the factor of W_J^T M^-1 W_J
  Eigen::VectorXd joint_rhs;             // 4(n-1)
  // 5. contact problem
  ChainDelassus delassus;                // gamma = G Lambda + c on the chain
  Eigen::VectorXd Lambda, gamma;         // m: contact impulses [N s] and velocities [m/s]
  ProxSolver solver;
  // 6./7. end of step
  Eigen::VectorXd u_A, u_E, q_A;  // 6n, 6n, 7n: the step's start and end
  std::vector<LinkPose> P_E;      // n poses at q_E
  Eigen::VectorXd delta;          // 6n, joint projection displacement
  Eigen::VectorXd Lambda_J;       // 4(n-1)
  std::vector<ContactForce> forces;  // contact forces of the step, for display
  // Warm start: the impulses of the previous step, 3 per contact. The ground sphere contacts
  // (keys 0..2n-1) by key; every other contact (obstacles, terrain) in a list sorted by key,
  // so memory and time do not grow with the number of obstacles or terrain triangles.
  struct WarmStart {
    ContactKey key = 0;
    double Lambda[3] = {0.0, 0.0, 0.0};
  };
  Eigen::VectorXd Lambda_prev;          // 3 per ground key
  std::vector<long> Lambda_prev_step;   // step number that wrote each ground key (-1: never)
  std::vector<char> is_active;          // by ground key: in this step's active set
  std::vector<WarmStart> warm, warm_next;  // the other contacts of the previous step, by key
  long step_count = 0;
  StageTimes* stage_times = nullptr;  // set to time the stages (benchmarks); not owned

  int n_ground_keys = 0;  // 2n
  int row_capacity = 0;
  void reserve_rows(int n_contacts, int m_rows);
};

// Contact keys (contact_key, is_ground_key, pair_key): geometry/contact_point.hpp.

/// Advances `state` by one step of length dt (section VI). `detector` may be null when the
/// model has no obstacles.
void step(const Model& model, const Options& opt, double dt, ObstacleDetector* detector,
          State& state, Workspace& ws, StepReport& report);

/// Projects q onto the joint manifold g_J(q) = 0 with mass-weighted Gauss-Newton iterations
/// (displacement M^-1 W_J lambda); velocities are untouched. Returns the final max |g_J|.
double project_joints(const Model& model, int iterations, Eigen::VectorXd& q, Workspace& ws);

}  // namespace snake
