#include "engine/events.hpp"

#include <limits>

#include "engine/checked_size.hpp"

namespace snake {

EventTracker::EventTracker(const Model& model) {
  const int n_ground = 2 * model.n;
  closed_.reserve(8 * model.n + 16);
  next_.reserve(8 * model.n + 16);
  ground_slot_.assign(n_ground, -1);
  ground_next_.assign(n_ground, -1);
}

void EventTracker::update(const Model&, const RunOptions& opt, const StepOutput& step, double t,
                          std::vector<Event>& out) {
  // The index of pair key `key` in `v` (ground keys through `slots`), or -1.
  auto find = [&](const std::vector<Entry>& v, const std::vector<int>& slots, ContactKey key) {
    if (is_ground_key(key)) return slots[key];
    for (std::size_t k = 0; k < v.size(); ++k)
      if (v[k].key == key) return static_cast<int>(k);
    return -1;
  };
  // Pass 1: the closed contacts of this step, each feature folded into its (link, target) pair.
  next_.clear();
  for (std::size_t k = 0; k < step.active.size(); ++k) {
    const ContactPoint& cp = step.active[k];
    const ContactRows& r = step.rows[k];
    const ContactKey key = pair_key(step.active_key[k]);
    const double gamma_N = step.gamma(r.row);
    if (gamma_N > opt.stick_velocity) continue;  // active but separating: open
    int slot = find(next_, ground_next_, key);
    if (slot < 0) {
      slot = static_cast<int>(next_.size());
      Entry e;
      e.key = key;
      e.link = cp.link;
      e.target = cp.target;
      next_.push_back(e);
      if (is_ground_key(key)) ground_next_[key] = slot;
    }
    Entry& e = next_[slot];
    if (r.nrows == 3) {
      e.friction = 1;
      if (step.gamma.segment<2>(r.row + 1).norm() > opt.stick_velocity) e.slip_now = 1;
    }
    const bool was_closed = find(closed_, ground_slot_, key) >= 0;
    if (!was_closed && step.W[k].w_N.dot(step.u_A.segment<6>(6 * cp.link)) < -opt.impact_velocity)
      e.impact = 1;
  }
  // Pass 2: events, in the order the contacts first appear in the active set.
  for (Entry& e : next_) {
    const bool slip = e.slip_now;
    const int prev = find(closed_, ground_slot_, e.key);
    if (prev < 0) {
      out.push_back({t, EventKind::ContactClose, e.link, e.target});
      if (e.impact) out.push_back({t, EventKind::Impact, e.link, e.target});
      if (e.friction) {
        e.slipping = slip;
        out.push_back({t, slip ? EventKind::Slip : EventKind::Stick, e.link, e.target});
      }
    } else {
      e.slipping = closed_[prev].slipping;
      if (e.friction && slip != static_cast<bool>(e.slipping)) {
        e.slipping = slip;
        out.push_back({t, slip ? EventKind::Slip : EventKind::Stick, e.link, e.target});
      }
    }
  }
  for (const Entry& e : closed_) {
    if (find(next_, ground_next_, e.key) >= 0) continue;
    Event ev;
    ev.t = t;
    ev.kind = EventKind::ContactOpen;
    ev.link = e.link;
    ev.target = e.target;
    out.push_back(ev);
  }
  for (const Entry& e : closed_)
    if (is_ground_key(e.key)) ground_slot_[e.key] = -1;
  closed_.swap(next_);
  for (std::size_t k = 0; k < closed_.size(); ++k)
    if (is_ground_key(closed_[k].key)) {
      ground_slot_[closed_[k].key] = static_cast<int>(k);
      ground_next_[closed_[k].key] = -1;
    }
}

int EventTracker::closed_count() const { return static_cast<int>(closed_.size()); }

}  // namespace snake
