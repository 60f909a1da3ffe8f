// Detection of the physical events of a step: contacts closing and opening, stick <-> slip,
// impacts. A contact is closed when it is in the active set and not separating
// (gamma_N <= stick_velocity); a closed frictional contact slips when |gamma_T| > stick_velocity;
// an impact is a closing with gamma_N(u_A) < -impact_velocity.
#pragma once

#include <vector>

#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/stepper.hpp"

namespace snake {

class EventTracker {
 public:
  explicit EventTracker(const Model& model);
  /// Compares the step just taken (in ws) with the previous one; appends events to `out`.
  void update(const Model& model, const Options& opt, const Workspace& ws, double t,
              std::vector<Event>& out);
  /// Closes every contact still closed (no events are written for that; for summaries).
  int closed_count() const;

 private:
  std::vector<char> closed_;    // by contact id
  std::vector<char> slipping_;  // by contact id
  std::vector<char> seen_;      // scratch: closed in this step
  std::vector<int> closed_ids_; // ids closed after the previous step
  std::vector<int> next_ids_;
};

}  // namespace snake
