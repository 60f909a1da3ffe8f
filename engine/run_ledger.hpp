// What the energy ledger (engine/ledger.hpp) reports of a whole run, apart from the step ledger
// it is computed from: the contact modes, the run's LedgerTotals (summary.json's energy and
// propulsion), the cost of transport. Free of the stepper's types: the public API
// (include/snakesim/result.hpp) includes it.
#pragma once

#include <vector>

#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/state.hpp"

namespace snake {

/// How an active contact ended its step: no normal impulse (open), or carrying force while its
/// tangential velocity gamma_T,E is at most RunOptions::stick_velocity (stick) or above (slip).
/// Frictionless contacts that carry force slip.
enum class ContactMode { Open, Stick, Slip };
const char* contact_mode_name(ContactMode m);  // "open", "stick", "slip"

/// Totals of a whole run, fed by the step ledgers (always on: summary.json reports them).
class LedgerTotals : public RunObserver {
 public:
  bool wants_ledger() const override { return true; }
  void on_start(const Model& model, const Options&, const State& s) override;
  void on_ledger(const Model& model, const State& s, const StepLedger& l) override;

  double kinetic_start = 0.0, potential_start = 0.0;  // [J]
  double kinetic = 0.0, potential = 0.0;              // at the last step end [J]
  double actuator_work = 0.0, actuator_energy = 0.0, friction_loss = 0.0, impact_loss = 0.0;
  double balance_error = 0.0;      // at the last step end [J]
  double max_balance_error = 0.0;  // largest |balance error| at any step end [J]
  /// By source: index 0 the ground, 1 + j obstacle j. Sum of the contact impulses
  /// Lambda_N n + Lambda_T [N s], and of the magnitudes of their horizontal parts [N s].
  std::vector<Vec3> impulse;
  std::vector<double> horizontal_impulse;
};

/// Cost of transport: actuator_energy / (total mass * |g| * horizontal distance) [-] (README,
/// "Outputs"); NaN when the denominator is not positive (no gravity, no distance).
double cost_of_transport(const Model& model, double actuator_energy, double horizontal_distance);

/// kinetic + potential - (kinetic + potential at the start) - actuator_work + friction_loss +
/// impact_loss [J].
double balance_error(double kinetic, double potential, double energy_start, double actuator_work,
                     double friction_loss, double impact_loss);

}  // namespace snake
