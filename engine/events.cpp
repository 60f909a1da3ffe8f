#include "engine/events.hpp"

#include <limits>

#include "engine/checked_size.hpp"

namespace snake {

EventTracker::EventTracker(const Model& model) {
  const int n_ground = 2 * model.n;
  closed_.reserve(8 * model.n + 16);
  next_.reserve(8 * model.n + 16);
  ground_slot_.assign(n_ground, -1);
  other_closed_.reserve(8 * model.n + 16);
  other_next_.reserve(8 * model.n + 16);
}

void EventTracker::update(const Model&, const RunOptions& opt, const StepOutput& step, double t,
                          std::vector<Event>& out) {
  // The step's arrays and the slots through local pointers: the entries' char fields may alias
  // anything, so members read in the loops would be read again after every store.
  const double v_stick = opt.stick_velocity, v_impact = opt.impact_velocity;
  const std::size_t n_active = step.active.size();
  const ContactPoint* active = step.active.data();
  const ContactRows* rows = step.rows.data();
  const ContactKey* active_key = step.active_key.data();
  const double* gamma = step.gamma.data();
  int* const ground_slot = ground_slot_.data();
  Entry* const closed = closed_.data();
  // The index of non-ground pair key `key` among the entries of v listed in `others`, or -1
  // (ground keys are found through ground_slot).
  auto find_other = [](const Entry* v, const std::vector<int>& others, ContactKey key) {
    for (int k : others)
      if (v[k].key == key) return k;
    return -1;
  };
  // Pass 1: the closed contacts of this step, each feature folded into its (link, target) pair.
  // A pair's entry in closed_ (the previous step) is looked up once, when the pair first
  // appears, and marked seen there: pass 2 and the openings need no further search. A ground
  // key is one contact, so it always starts an entry.
  next_.clear();
  other_next_.clear();
  for (std::size_t k = 0; k < n_active; ++k) {
    const ContactRows& r = rows[k];
    if (gamma[r.row] > v_stick) continue;  // active but separating: open
    const ContactPoint& cp = active[k];
    const ContactKey key = pair_key(active_key[k]);
    const bool ground = is_ground_key(key);
    const int slot = ground ? -1 : find_other(next_.data(), other_next_, key);
    if (slot < 0 && !ground) other_next_.push_back(static_cast<int>(next_.size()));
    Entry& e = slot < 0 ? next_.emplace_back() : next_[static_cast<std::size_t>(slot)];
    if (slot < 0) {
      e.key = key;
      e.link = cp.link;
      e.target = cp.target;
      e.prev = ground ? ground_slot[key] : find_other(closed, other_closed_, key);
      if (e.prev >= 0) closed[e.prev].seen = 1;
    }
    if (r.nrows == 3) {
      e.friction = 1;
      if (Eigen::Map<const Eigen::Vector2d>(gamma + r.row + 1).norm() > v_stick) e.slip_now = 1;
    }
    if (e.prev < 0 && !e.impact && step.W[k].w_N.dot(step.u_A.segment<6>(6 * cp.link)) < -v_impact)
      e.impact = 1;
  }
  // Pass 2: events, in the order the contacts first appear in the active set; the ground
  // pairs' slots move to this step's entries (the openings below are other keys).
  Entry* const next = next_.data();
  const std::size_t n_next = next_.size();
  for (std::size_t j = 0; j < n_next; ++j) {
    Entry& e = next[j];
    const bool slip = e.slip_now;
    if (e.prev < 0) {
      out.push_back({t, EventKind::ContactClose, e.link, e.target});
      if (e.impact) out.push_back({t, EventKind::Impact, e.link, e.target});
      if (e.friction) {
        e.slipping = slip;
        out.push_back({t, slip ? EventKind::Slip : EventKind::Stick, e.link, e.target});
      }
    } else {
      e.slipping = closed[e.prev].slipping;
      if (e.friction && slip != static_cast<bool>(e.slipping)) {
        e.slipping = slip;
        out.push_back({t, slip ? EventKind::Slip : EventKind::Stick, e.link, e.target});
      }
    }
    if (is_ground_key(e.key)) ground_slot[e.key] = static_cast<int>(j);
  }
  // Openings; a ground pair that opened leaves the slots (the others are rebuilt each step).
  const std::size_t n_closed = closed_.size();
  for (std::size_t j = 0; j < n_closed; ++j) {
    const Entry& e = closed[j];
    if (e.seen) continue;
    Event ev;
    ev.t = t;
    ev.kind = EventKind::ContactOpen;
    ev.link = e.link;
    ev.target = e.target;
    out.push_back(ev);
    if (is_ground_key(e.key)) ground_slot[e.key] = -1;
  }
  closed_.swap(next_);
  other_closed_.swap(other_next_);
}

int EventTracker::closed_count() const { return static_cast<int>(closed_.size()); }

}  // namespace snake
