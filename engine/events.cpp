#include "engine/events.hpp"

namespace snake {

EventTracker::EventTracker(const Model& model) {
  const int n_ids = 2 * model.n + model.n * static_cast<int>(model.obstacles.size());
  closed_.assign(n_ids, 0);
  slipping_.assign(n_ids, 0);
  seen_.assign(n_ids, 0);
  closed_ids_.reserve(6 * model.n + 16);
  next_ids_.reserve(6 * model.n + 16);
}

void EventTracker::update(const Model& model, const Options& opt, const Workspace& ws, double t,
                          std::vector<Event>& out) {
  next_ids_.clear();
  for (std::size_t k = 0; k < ws.active.size(); ++k) {
    const ContactPoint& cp = ws.active[k];
    const ContactRows& r = ws.rows[k];
    const int id = ws.active_id[k];
    const double gamma_N = ws.gamma(r.row);
    if (gamma_N > opt.stick_velocity) continue;  // active but separating: open
    seen_[id] = 1;
    next_ids_.push_back(id);
    const bool slip = r.nrows == 3 && ws.gamma.segment<2>(r.row + 1).norm() > opt.stick_velocity;
    if (!closed_[id]) {
      closed_[id] = 1;
      out.push_back({t, EventKind::ContactClose, cp.link, cp.target});
      const double gamma_N_A = cp.w_N.dot(ws.u_A.segment<6>(6 * cp.link));
      if (gamma_N_A < -opt.impact_velocity) out.push_back({t, EventKind::Impact, cp.link, cp.target});
      if (r.nrows == 3) {
        slipping_[id] = slip;
        out.push_back({t, slip ? EventKind::Slip : EventKind::Stick, cp.link, cp.target});
      }
    } else if (r.nrows == 3 && slip != static_cast<bool>(slipping_[id])) {
      slipping_[id] = slip;
      out.push_back({t, slip ? EventKind::Slip : EventKind::Stick, cp.link, cp.target});
    }
  }
  for (int id : closed_ids_) {
    if (seen_[id]) continue;
    closed_[id] = 0;
    slipping_[id] = 0;
    Event e;
    e.t = t;
    e.kind = EventKind::ContactOpen;
    if (id < 2 * model.n) {
      e.link = id / 2;
      e.target = id % 2 == 0 ? kGroundFront : kGroundRear;
    } else {
      const int nu = static_cast<int>(model.obstacles.size());
      e.link = (id - 2 * model.n) / nu;
      e.target = (id - 2 * model.n) % nu;
    }
    out.push_back(e);
  }
  for (int id : next_ids_) seen_[id] = 0;
  closed_ids_.swap(next_ids_);
}

int EventTracker::closed_count() const { return static_cast<int>(closed_ids_.size()); }

}  // namespace snake
