// The step ledger: what one Moreau step exchanged with the world, in the scheme's own impulses
// and velocities, for the energy ledger, contacts.csv and the propulsion totals.
//
// With u_mid = (u_A + u_E) / 2 and the step's force directions W (at q_M), the discrete
// equations of motion M (u_E - u_A) = (h + tau_C) dt + W Lambda + W_J Lambda_J (section VI)
// give the discrete energy identity
//   T_E - T_A = u_mid^T M (u_E - u_A)
//             = dt u_mid^T tau_C + dt u_mid^T h + gamma_mid^T Lambda + u_mid^T W_J Lambda_J,
// gamma_mid = W^T u_mid. Its terms, per step:
//   actuator work    dt u_mid^T tau_C = dt sum_j (tau_h,j rate_h,j + tau_v,j rate_v,j)
//   actuator energy  dt sum_j (|tau_h,j rate_h,j| + |tau_v,j rate_v,j|)
//     with the joint rates rate_h = (omega_i)_2 - (R_rel omega_(i+1))_2,
//     rate_v = (R_rel^T omega_i)_1 - (omega_(i+1))_1, R_rel = R_i^T R_(i+1) at q_M (eq. 52)
//   friction loss    -sum_c Lambda_T,c . gamma_T,mid,c       (>= 0 up to O(dt^2) a step)
//   impact loss      -sum_c Lambda_N,c gamma_N,mid,c         (normal impulses' work, negated)
// The gravity term dt u_mid^T h_gravity is minus the change of the potential energy; what is
// left (the gyroscopic term evaluated at omega_A, the joint impulses' work on u_A, the joint
// projection's shift of the potential energy) is the scheme's error, the balance error.
#pragma once

#include <vector>

#include "engine/contact.hpp"
#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/run_ledger.hpp"
#include "engine/state.hpp"
#include "engine/stepper.hpp"

namespace snake {

/// One active contact of a step.
struct ContactImpulse {
  ContactKey id = 0;             // contact_key (engine/stepper.hpp): same contact, same key
  int link = 0;                  // 0-based
  int target = kGroundFront;     // as in ContactPoint
  Vec3 point = Vec3::Zero();     // contact point at q_M, in I [m]
  Vec3 normal = Vec3::UnitZ();   // unit normal at q_M, in I, towards the link
  double Lambda_N = 0.0;         // normal impulse [N s]
  Vec3 Lambda_T = Vec3::Zero();  // friction impulse t1 Lambda_T1 + t2 Lambda_T2, in I [N s]
  double gap = 0.0;              // g(q_M) [m]
  ContactMode mode = ContactMode::Open;
};

/// The impulse Lambda_N n + Lambda_T [N s] of one active contact and its source (0 the ground and
/// the terrain, 1 + j obstacle j), for LedgerTotals.
struct SourceImpulse {
  Vec3 P = Vec3::Zero();
  std::size_t source = 0;
};

struct StepLedger {
  explicit StepLedger(const Model& model);
  double t_A = 0.0, t_E = 0.0;           // the step [s]
  double actuator_work = 0.0;            // [J], as above
  double actuator_energy = 0.0;          // [J]
  double friction_loss = 0.0;            // [J]
  double impact_loss = 0.0;              // [J]
  std::vector<ContactImpulse> contacts;  // the active contacts of the step (if with_contacts)
  std::vector<SourceImpulse> impulses;   // the impulse of each active contact (always)
  bool with_contacts = true;             // contacts was filled
};

/// Fills `out` from the output of the step just taken (from t_A, length dt); `with_contacts`
/// false leaves out.contacts empty (the totals need only out.impulses: contacts.csv and
/// Simulation::contacts() need the list). Allocates nothing unless the step had more active
/// contacts than any before (like the Workspace).
void step_ledger(const Model& model, const RunOptions& opt, const StepOutput& step, double t_A,
                 double dt, StepLedger& out, bool with_contacts = true);

/// The part of a step [t_A, t_E] that falls into sample intervals: a sample at t_s takes the
/// fraction of the step between the last sample (or t_A) and t_s, and the rest goes to the next
/// interval, so interval sums add up to the step's totals exactly.
class StepSplit {
 public:
  /// A new step: returns the fraction of the previous step not yet taken by a sample.
  double begin(double t_A, double t_E);
  /// The fraction of the current step in (last sample, t_s]; 0 when there is no current step.
  double take(double t_s);

 private:
  double t_A_ = 0.0, t_E_ = 0.0, done_ = 1.0;  // done_: fraction already taken
};

}  // namespace snake
