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
  other_closed_.reserve(8 * model.n + 16);
  other_next_.reserve(8 * model.n + 16);
}

void EventTracker::update(const Model&, const RunOptions& opt, const StepOutput& step, double t,
                          std::vector<Event>& out) {
  // The index of pair key `key` in `v`, or -1: ground keys through `slots`, the others by a
  // search of `others` (the indices of v's entries that are not ground contacts).
  auto find = [&](const std::vector<Entry>& v, const std::vector<int>& slots,
                  const std::vector<int>& others, ContactKey key) {
    if (is_ground_key(key)) return slots[key];
    for (int k : others)
      if (v[static_cast<std::size_t>(k)].key == key) return k;
    return -1;
  };
  // Pass 1: the closed contacts of this step, each feature folded into its (link, target) pair.
  // A pair's entry in closed_ (the previous step) is looked up once, when the pair first
  // appears, and marked seen there: pass 2 and the openings need no further search.
  next_.clear();
  other_next_.clear();
  for (std::size_t k = 0; k < step.active.size(); ++k) {
    const ContactRows& r = step.rows[k];
    const double gamma_N = step.gamma(r.row);
    if (gamma_N > opt.stick_velocity) continue;  // active but separating: open
    const ContactPoint& cp = step.active[k];
    const ContactKey key = pair_key(step.active_key[k]);
    int slot = find(next_, ground_next_, other_next_, key);
    if (slot < 0) {
      slot = static_cast<int>(next_.size());
      Entry e;
      e.key = key;
      e.link = cp.link;
      e.target = cp.target;
      e.prev = find(closed_, ground_slot_, other_closed_, key);
      if (e.prev >= 0) closed_[static_cast<std::size_t>(e.prev)].seen = 1;
      next_.push_back(e);
      if (is_ground_key(key))
        ground_next_[key] = slot;
      else
        other_next_.push_back(slot);
    }
    Entry& e = next_[static_cast<std::size_t>(slot)];
    if (r.nrows == 3) {
      e.friction = 1;
      if (step.gamma.segment<2>(r.row + 1).norm() > opt.stick_velocity) e.slip_now = 1;
    }
    if (e.prev < 0 && !e.impact &&
        step.W[k].w_N.dot(step.u_A.segment<6>(6 * cp.link)) < -opt.impact_velocity)
      e.impact = 1;
  }
  // Pass 2: events, in the order the contacts first appear in the active set.
  for (Entry& e : next_) {
    const bool slip = e.slip_now;
    if (e.prev < 0) {
      out.push_back({t, EventKind::ContactClose, e.link, e.target});
      if (e.impact) out.push_back({t, EventKind::Impact, e.link, e.target});
      if (e.friction) {
        e.slipping = slip;
        out.push_back({t, slip ? EventKind::Slip : EventKind::Stick, e.link, e.target});
      }
    } else {
      e.slipping = closed_[static_cast<std::size_t>(e.prev)].slipping;
      if (e.friction && slip != static_cast<bool>(e.slipping)) {
        e.slipping = slip;
        out.push_back({t, slip ? EventKind::Slip : EventKind::Stick, e.link, e.target});
      }
    }
  }
  // Openings; a ground pair that opened leaves the slots (the others are overwritten below).
  for (const Entry& e : closed_) {
    if (e.seen) continue;
    Event ev;
    ev.t = t;
    ev.kind = EventKind::ContactOpen;
    ev.link = e.link;
    ev.target = e.target;
    out.push_back(ev);
    if (is_ground_key(e.key)) ground_slot_[e.key] = -1;
  }
  closed_.swap(next_);
  other_closed_.swap(other_next_);
  for (std::size_t k = 0; k < closed_.size(); ++k)
    if (is_ground_key(closed_[k].key)) {
      ground_slot_[closed_[k].key] = static_cast<int>(k);
      ground_next_[closed_[k].key] = -1;
    }
}

int EventTracker::closed_count() const { return static_cast<int>(closed_.size()); }

}  // namespace snake
