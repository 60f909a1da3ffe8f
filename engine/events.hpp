// Detection of the physical events of a step: contacts closing and opening, stick <-> slip,
// impacts. A contact is closed when it is in the active set and not separating
// (gamma_N <= stick_velocity); a closed frictional contact slips when |gamma_T| > stick_velocity;
// an impact is a closing with gamma_N(u_A) < -impact_velocity.
// Events are per contact as written in events.csv (link, target): the up to three features of a
// link and a box or mesh obstacle (ContactPoint::feature) are one contact there. It is closed
// when any of its features is closed, slips when any closed frictional feature slips, and
// closes with an impact when any closing feature hits at more than impact_velocity.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/stepper.hpp"

namespace snake {

class EventTracker {
 public:
  explicit EventTracker(const Model& model);
  /// Compares the step just taken (its output `step`) with the previous one; appends events to
  /// `out`.
  void update(const Model& model, const RunOptions& opt, const StepOutput& step, double t,
              std::vector<Event>& out);
  /// How many contacts are closed after the last update() (it changes nothing; for summaries).
  int closed_count() const;

 private:
  // One (link, target) contact closed in a step. Ground sphere contacts are found by their key
  // (0..2n-1) through ground_slot_, and each is one contact (keys are unique within a step); the
  // others (obstacles, terrain) by a search of the step's short list, so nothing here grows with
  // the number of obstacles or terrain triangles.
  struct Entry {
    ContactKey key = 0;  // pair_key of the contact
    int link = 0, target = 0;
    char slipping = 0;                            // the state carried to the next step
    char slip_now = 0, friction = 0, impact = 0;  // scratch of the step that closed it
    char seen = 0;  // closed_ only: closed again in the step being updated
    int prev = -1;  // next_ only: index in closed_ of the same pair, or -1
  };
  std::vector<Entry> closed_;     // closed after the previous step, in order of appearance
  std::vector<Entry> next_;       // closed in this step
  std::vector<int> ground_slot_;  // by ground key: index in closed_ (prev) or -1
  std::vector<int> other_closed_, other_next_;  // indices of the other entries of closed_, next_
};

}  // namespace snake
