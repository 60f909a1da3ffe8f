// EventTracker (engine/events.cpp) on its own: hand-made step outputs (StepOutput: active
// contacts, their rows, gamma and u_A) and the events they give.
#include <gtest/gtest.h>

#include <vector>

#include "engine/events.hpp"
#include "engine/stepper.hpp"

namespace snake {
namespace {

// The active set of one step: contacts with their rows and velocities gamma.
struct ActiveSet {
  std::vector<ContactPoint> contacts;
  std::vector<Eigen::Vector3d> gamma;  // (gamma_N, gamma_T1, gamma_T2) per contact
  std::vector<int> nrows;
};

void fill(StepOutput& out, const ActiveSet& s) {
  out.active = s.contacts;
  // Every contact's w_N along +z of its link's velocity.
  ForceDirections W;
  W.w_N(2) = 1.0;
  out.W.assign(s.contacts.size(), W);
  out.active_key.clear();
  out.rows.clear();
  out.m = 0;
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    ContactRows r;
    r.row = out.m;
    r.nrows = s.nrows[k];
    r.mu = r.nrows == 3 ? 0.5 : 0.0;
    out.rows.push_back(r);
    out.active_key.push_back(contact_key(s.contacts[k]));
    out.m += r.nrows;
  }
  out.gamma = Eigen::VectorXd::Zero(out.m);
  for (std::size_t k = 0; k < s.contacts.size(); ++k)
    out.gamma.segment(out.rows[k].row, out.rows[k].nrows) = s.gamma[k].head(out.rows[k].nrows);
}

ContactPoint contact(int link, int target, int feature = 0) {
  ContactPoint c;
  c.link = link;
  c.target = target;
  c.feature = feature;
  return c;
}

std::vector<EventKind> kinds(const std::vector<Event>& ev) {
  std::vector<EventKind> k;
  for (const Event& e : ev) k.push_back(e.kind);
  return k;
}

TEST(EngineEvents, CloseSlipStickOpen) {
  Model model;
  model.n = 3;
  Workspace ws(model);
  ws.out.u_A = Eigen::VectorXd::Zero(6 * model.n);
  EventTracker tracker(model);
  const RunOptions opt;
  std::vector<Event> ev;

  // Step 1: the ground under link 0's front sphere closes, sliding; obstacle 2 touches link 1
  // (frictionless) and separates at once: active but open, no event.
  fill(ws.out, {{contact(0, kGroundFront), contact(1, 2)},
                {Eigen::Vector3d(0.0, 0.1, 0.0), Eigen::Vector3d(0.5, 0.0, 0.0)},
                {3, 1}});
  tracker.update(model, opt, ws.out, 0.001, ev);
  EXPECT_EQ(kinds(ev), (std::vector<EventKind>{EventKind::ContactClose, EventKind::Slip}));
  EXPECT_EQ(ev[0].link, 0);
  EXPECT_EQ(ev[0].target, kGroundFront);
  EXPECT_DOUBLE_EQ(ev[0].t, 0.001);
  EXPECT_EQ(tracker.closed_count(), 1);

  // Step 2: it sticks; nothing else changes.
  ev.clear();
  fill(ws.out, {{contact(0, kGroundFront)}, {Eigen::Vector3d::Zero()}, {3}});
  tracker.update(model, opt, ws.out, 0.002, ev);
  EXPECT_EQ(kinds(ev), (std::vector<EventKind>{EventKind::Stick}));

  // Step 3: the same again: no events.
  ev.clear();
  tracker.update(model, opt, ws.out, 0.003, ev);
  EXPECT_TRUE(ev.empty());

  // Step 4: it leaves the active set: it opens.
  ev.clear();
  fill(ws.out, {{}, {}, {}});
  tracker.update(model, opt, ws.out, 0.004, ev);
  EXPECT_EQ(kinds(ev), (std::vector<EventKind>{EventKind::ContactOpen}));
  EXPECT_EQ(tracker.closed_count(), 0);
}

// The features of one (link, obstacle) pair are one contact in events.csv; a closing with an
// approach faster than impact_velocity is an impact.
TEST(EngineEvents, FeaturesFoldIntoOnePairAndImpacts) {
  Model model;
  model.n = 2;
  Workspace ws(model);
  ws.out.u_A = Eigen::VectorXd::Zero(6 * model.n);
  ws.out.u_A(6 * 1 + 2) = -1.0;  // link 1 moves down at 1 m/s: w_N^T u_A = -1
  EventTracker tracker(model);
  const RunOptions opt;
  std::vector<Event> ev;
  fill(ws.out, {{contact(1, 0, 1), contact(1, 0, 2), contact(1, terrain_target(0))},
                {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
                {1, 1, 1}});
  tracker.update(model, opt, ws.out, 0.01, ev);
  EXPECT_EQ(kinds(ev), (std::vector<EventKind>{EventKind::ContactClose, EventKind::Impact,
                                               EventKind::ContactClose, EventKind::Impact}));
  EXPECT_EQ(ev[0].target, 0);
  EXPECT_EQ(ev[2].target, terrain_target(0));
  EXPECT_EQ(tracker.closed_count(), 2);
  // Still closed next step (one feature left): no new close, no impact.
  ev.clear();
  ws.out.u_A.setZero();
  fill(ws.out, {{contact(1, 0, 2), contact(1, terrain_target(0))},
                {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
                {1, 1}});
  tracker.update(model, opt, ws.out, 0.02, ev);
  EXPECT_TRUE(ev.empty());
}

}  // namespace
}  // namespace snake
