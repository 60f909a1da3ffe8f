#include "engine/stepper.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/checked_size.hpp"
#include "engine/control.hpp"
#include "engine/dynamics.hpp"
#include "engine/force_directions.hpp"
#include "engine/ground.hpp"
#include "engine/kinematics.hpp"

namespace snake {

namespace {

// A contact within contact_slop of touching (either side) rests: its law acts on gamma_N, with
// no gap correction. Redundant resting contacts (a flat snake has 2n ground contacts for n + 1
// vertical freedoms) then ask for consistent normal velocities; their tiny gaps (the curvature
// of the motion over a step, ~1e-7 m) would otherwise ask for different ones.
bool resting(const StepOptions& opt, double g) {
  return std::abs(g) <= std::max(opt.activation_tol, opt.contact_slop);
}

using Mat4 = Eigen::Matrix4d;

int n_joints(const Model& model) { return std::max(model.n - 1, 0); }

double max_point_speed(const Model& model, const Eigen::VectorXd& u) {
  double v = 0.0;
  for (int i = 0; i < model.n; ++i)
    v = std::max(v, u.segment<3>(6 * i).norm() +
                        u.segment<3>(6 * i + 3).norm() * (model.body(i).L_GS + model.body(i).L_SC));
  return v;
}

// Room in Lambda, gamma and the solver for n_contacts contacts of m_rows rows.
void reserve_rows(StepOutput& out, StepScratch& s, int n_contacts, int m_rows) {
  if (m_rows <= s.row_capacity && n_contacts <= s.solver.capacity()) return;
  s.row_capacity = std::max(m_rows, 2 * s.row_capacity);
  out.Lambda.resize(s.row_capacity);
  out.gamma.resize(s.row_capacity);
  s.solver.reserve(std::max(s.row_capacity, n_contacts));
}

}  // namespace

Workspace::Workspace(const Model& model) {
  const int n = model.n;
  const int nj = n_joints(model);
  StepOutput& o = out;
  StepScratch& s = scratch;
  o.q_M.resize(7 * n);
  o.P_M.resize(n);
  s.link_contacts.assign(n, 0);
  o.P_E.resize(n);
  s.h_M.resize(6 * n);
  s.tau_C.resize(6 * n);
  s.u_free.resize(6 * n);
  o.u_A.resize(6 * n);
  o.u_E.resize(6 * n);
  s.delta.resize(6 * n);
  s.joints.resize(model);
  s.damping.resize(model);
  s.joint_rhs.resize(4 * nj);
  o.joint_command.assign(nj, JointCommand{});
  o.joint_torque.assign(nj, JointCommand{});
  s.Lambda_J.resize(4 * nj);
  // Box and mesh obstacles give up to 3 contacts per link: room for a snake along one wall.
  s.candidates.reserve(6 * n + 16);
  s.candidate_W.reserve(6 * n + 16);
  o.candidates_E.reserve(6 * n + 16);
  s.ground_candidates.reserve(2 * n);
  s.ground_W.reserve(2 * n);
  o.active.reserve(8 * n + 16);
  o.W.reserve(8 * n + 16);
  o.active_key.reserve(8 * n + 16);
  o.rows.reserve(8 * n + 16);
  o.forces.reserve(8 * n + 16);
  s.gap_offset.reserve(8 * n + 16);
  warm.n_ground_keys = 2 * n;
  warm.Lambda_prev.setZero(3 * warm.n_ground_keys);
  warm.Lambda_prev_step.assign(warm.n_ground_keys, -1);
  s.is_active.assign(warm.n_ground_keys, 0);
  warm.warm.reserve(8 * n + 16);
  warm.warm_next.reserve(8 * n + 16);
  s.delassus.reserve(model, 4 * n, 3 * 4 * n);
  reserve_rows(o, s, 4 * n, 3 * 4 * n);
}

namespace {

// Whether the non-ground contact `key` is in the active set (ground keys use is_active).
bool in_active(const StepOutput& out, ContactKey key) {
  for (const ContactKey k : out.active_key)
    if (k == key) return true;
  return false;
}

// The previous step's impulses of a non-ground contact, or null.
const WarmStartStore::Entry* find_warm(const WarmStartStore& store, ContactKey key) {
  auto it =
      std::lower_bound(store.warm.begin(), store.warm.end(), key,
                       [](const WarmStartStore::Entry& w, ContactKey k) { return w.key < k; });
  return it != store.warm.end() && it->key == key ? &*it : nullptr;
}

// The step's fixed inputs, passed to every stage.
struct StepInput {
  const Model& model;
  const StepOptions& opt;
  double dt;
  ObstacleDetector* detector;  // null without obstacles and terrain
  bool detects() const { return detector && (!model.obstacles.empty() || !model.terrain.empty()); }
};

// 1. midpoint: q_M = q_A + dt/2 F(q_A) u_A and the poses there.
void stage_midpoint(const StepInput& in, const State& state, StepOutput& out) {
  out.u_A = state.u;
  advance(in.model, state.q, state.u, 0.5 * in.dt, out.q_M);
  normalize_quaternions(in.model, out.q_M);
  link_poses(in.model, out.q_M, out.P_M.data());
}

// 2. smooth forces and control torques at the midpoint (velocities of t_A), and the free
// velocity u_free = u_A + M^-1 (h_M + tau_C) dt.
void stage_smooth_forces(const StepInput& in, const State& state, Controller& controller,
                         StepOutput& out, StepScratch& s) {
  const std::vector<LinkPose>& P_M = out.P_M;
  const Model& model = in.model;
  const int n = model.n;
  const double dt = in.dt;
  const double t_M = state.t + 0.5 * dt;
  out.joint_command_kind = controller.kind();
  if (n > 1)
    controller.command(ControlInput{model, t_M, P_M.data(), state.u}, out.joint_command.data());
  control_torques(model, P_M.data(), state.u, out.joint_command_kind, out.joint_command.data(),
                  s.tau_C, out.joint_torque.data());
  if (in.opt.gyroscopic_predictor) {
    // The body rates at t_M, predicted by half an explicit step of the free Euler equations,
    // make the gyroscopic term a midpoint evaluation (second order) instead of an explicit one.
    smooth_forces(model, state.u, s.h_M);
    s.delta = state.u;
    for (int i = 0; i < n; ++i)
      s.delta.segment<3>(6 * i + 3) +=
          0.5 * dt *
          s.joints.Minv[static_cast<std::size_t>(i)].tail<3>().cwiseProduct(
              s.h_M.segment<3>(6 * i + 3) + s.tau_C.segment<3>(6 * i + 3));
    smooth_forces(model, s.delta, s.h_M);
  } else {
    smooth_forces(model, state.u, s.h_M);
  }
  for (int i = 0; i < n; ++i)
    s.u_free.segment<6>(6 * i) =
        state.u.segment<6>(6 * i) + s.joints.Minv[static_cast<std::size_t>(i)].cwiseProduct(
                                        s.h_M.segment<6>(6 * i) + s.tau_C.segment<6>(6 * i)) *
                                        dt;
}

// Implicit damping applies to the step: the PD law's derivative terms at u_E
// (engine/joint_damping.hpp), in the joint stage and in the contact problem.
bool implicit_damping(const StepInput& in, const StepOutput& out) {
  return in.model.control.implicit_damping &&
         out.joint_command_kind == Controller::Kind::References;
}

// 3. joints: W_J and the factor of W_J^T M^-1 W_J at q_M, and the joint-consistent free
// velocity u_free,J (which the predictive activation uses: the joints pass a push on one link
// to its neighbours).
void stage_joints(const StepInput& in, StepOutput& out, StepScratch& s) {
  s.joints.factor(in.model, out.P_M.data());
  if (implicit_damping(in, out))
    s.damping.apply(in.model, in.dt, out.P_M.data(), s.joints, s.u_free, out.joint_torque.data());
  else
    s.joints.remove_violation(s.u_free, s.joint_rhs, s.Lambda_J);
}

// Rows in Lambda of the active contacts from `first` on, the ones not numbered yet (stage 4:
// all, and stage 5's re-checks: those added), and their keys.
void number_rows(const StepOptions& opt, std::size_t first, StepOutput& out, StepScratch& s) {
  // rows and active_key keep their slots from step to step (a resize within the capacity
  // allocates nothing and value-initialises only the entries beyond the current size), written
  // through locals: the stores could alias the vectors' members.
  const std::size_t end = out.active.size();
  out.rows.resize(end);
  out.active_key.resize(end);
  const ContactPoint* active = out.active.data();
  ContactRows* rows = out.rows.data();
  ContactKey* keys = out.active_key.data();
  int m = first == 0 ? 0 : out.m;
  for (std::size_t k = first; k < end; ++k) {
    const ContactPoint& cp = active[k];
    ContactRows& r = rows[k];
    r.row = m;
    r.mu = cp.mu;
    r.s1 = cp.friction_scale(0);
    r.s2 = cp.friction_scale(1);
    r.s1b = cp.friction_scale_backward > 0.0 ? cp.friction_scale_backward : r.s1;
    r.nrows = cp.mu > 0.0 ? 3 : 1;
    const bool ground = cp.target < 0;
    r.r_N = ground ? opt.r_N : opt.r_H;
    // On the friction ellipse the law is the disk's in the scaled variables Lambda' = S^-1
    // Lambda_T, gamma' = S gamma_T (engine/solver.cpp), which change the ratio of impulse to
    // velocity by 1 / (s1 s2) on average: the prox parameter follows, so that Newton weighs
    // impulses against velocities as on the disk (paper scene along 0.05, across 0.5: 2.29 ->
    // ~2.0 iterations a step). The solution does not depend on r.
    // Scales: the geometric mean of the two halves' s1 (engine/solver.cpp, half_rows).
    r.r_T = opt.r_T / ((r.s1b == r.s1 ? r.s1 : std::sqrt(r.s1 * r.s1b)) * r.s2);
    keys[k] = contact_key(cp);
    m += r.nrows;
  }
  out.m = m;
  // After the loop: a char store may alias anything, the pointers above too.
  char* is_active = s.is_active.data();
  for (std::size_t k = first; k < end; ++k)
    if (is_ground_key(keys[k])) is_active[keys[k]] = 1;
  reserve_rows(out, s, static_cast<int>(end), m);
}

// 4. contacts: the active sets I (ground, eq. 48) and H (obstacles, eq. 49) at q_M and their
// rows.
void stage_contacts(const StepInput& in, const State& state, StepOutput& out, StepScratch& s) {
  const Model& model = in.model;
  const StepOptions& opt = in.opt;
  const int n = model.n;
  const double dt = in.dt;
  // The active set is written in place, into the slots (ContactPoint, ForceDirections) the last
  // step left, which every write fills in full (issue 29): only the slots beyond the last step's
  // active count are constructed (within the reserved capacity), not all 2n ground contacts.
  std::size_t n_active = 0;
  auto next_slot = [&]() {
    if (n_active == out.active.size()) {
      out.active.emplace_back();
      out.W.emplace_back();
    }
  };
  // Predicted gap at the next step's midpoint q_M + dt u, from the free approach or the last
  // velocity, whichever closes faster (predictive_contacts only): min(0, a, b) in that order.
  auto predicted = [&](const ContactPoint& cp, const ForceDirections& W) {
    double v = 0.0;
    const double a = W.w_N.dot(s.u_free.segment<6>(6 * cp.link));
    const double b = W.w_N.dot(state.u.segment<6>(6 * cp.link));
    if (a < v) v = a;
    if (b < v) v = b;
    return cp.g + dt * v;
  };
  auto activates = [&](const ContactPoint& cp, const ForceDirections& W) {
    return cp.g <= opt.activation_tol ||
           (opt.predictive_contacts && predicted(cp, W) <= opt.activation_tol);
  };
  auto activate = [&](const std::vector<ContactPoint>& cand,
                      const std::vector<ForceDirections>& W) {
    for (std::size_t k = 0; k < cand.size(); ++k)
      if (activates(cand[k], W[k])) {
        next_slot();
        out.active[n_active] = cand[k];
        out.W[n_active] = W[k];
        ++n_active;
      }
  };
  // Ground sphere contacts: the touching ones, or all of them when predictive contacts may
  // activate (and, after the solve, re-check) the others. Built in place in the active set (on
  // the paper scene nearly all of them activate); those that do not are copied to
  // ground_candidates, which the re-checks after the solve go through, and their slot is reused.
  s.ground_candidates.clear();
  s.ground_W.clear();
  const double ground_mu = model.ground_friction.max_mu();
  if (model.has_ground) {
    // 2n slots (the ones beyond the last step's active count constructed here), written through
    // local pointers: the vectors' members are not reloaded after every store.
    const std::size_t slots = 2 * static_cast<std::size_t>(n);
    if (out.active.size() < slots) {
      out.active.resize(slots);
      out.W.resize(slots);
    }
    ContactPoint* const active = out.active.data();
    ForceDirections* const W_active = out.W.data();
    const LinkPose* const P_M = out.P_M.data();
    for (int i = 0; i < n; ++i) {
      const LinkPose& P = P_M[i];
      // The plane's frame in B_i, shared by the link's two spheres.
      const BodyFrame B = body_frame(P, model.ground_frame.col(2), model.ground_frame.col(0),
                                     model.ground_frame.col(1));
      for (int f = 0; f < 2; ++f) {
        const bool front = f == 0;
        if (opt.predictive_contacts || ground_gap(model, P, i, front) <= opt.activation_tol) {
          ContactPoint& cp = active[n_active];
          ForceDirections& W = W_active[n_active];
          set_ground_contact(model, ground_mu, P, i, front, cp);
          ground_force_directions(model, opt.friction_point, P, B, cp, W);
          if (activates(cp, W)) {
            ++n_active;
          } else {
            s.ground_candidates.push_back(cp);
            s.ground_W.push_back(W);
          }
        }
      }
    }
  }
  if (in.detects()) {
    s.candidates.clear();
    const double travel = 2.0 * max_point_speed(model, state.u) * dt;
    const double margin = std::max(opt.obstacle_margin, travel);
    const double terrain_margin =
        std::max(std::min(opt.terrain_margin, opt.obstacle_margin), travel);
    in.detector->detect(out.P_M.data(), margin, terrain_margin, s.candidates);
    s.candidate_W.clear();
    for (ContactPoint& cp : s.candidates)
      force_directions(model, opt.friction_point, out.P_M[cp.link], cp,
                       s.candidate_W.emplace_back());
    activate(s.candidates, s.candidate_W);
  }
  out.active.resize(n_active);  // shrinks (or keeps): no construction
  out.W.resize(n_active);
  number_rows(opt, 0, out, s);
}

// 5. contact problem, on the joint-consistent free velocity u_free,J, warm-started by contact
// key; 6. velocities u_E = u_free,J + M_J^-1 W Lambda (with implicit damping M_D^-1, which
// keeps the damping law at u_E, and the damping torques the contact impulses add). With predictive
// contacts, an inactive contact that u_E (not only the free motion) drives through its surface by
// the next midpoint joins the active set and the problem is solved again (rarely: a link pushed
// down by its neighbours; at most twice more).
SolveResult stage_contact_problem(const StepInput& in, StageClock& clock, StepOutput& out,
                                  const WarmStartStore& warm, StepScratch& s) {
  const StepOptions& opt = in.opt;
  const double dt = in.dt;
  SolveResult sr;
  std::size_t solved = 0;  // contacts whose Lambda comes from the previous round
  for (int round = 0;; ++round) {
    const int m = out.m;
    auto Lambda = out.Lambda.head(m);
    auto gamma = out.gamma.head(m);
    {  // warm start, through locals (Eigen's packet stores may alias the vectors' members)
      const std::size_t n = out.active.size();
      const ContactKey* keys = out.active_key.data();
      const ContactRows* rows = out.rows.data();
      const long* prev_step = warm.Lambda_prev_step.data();
      const double* Lambda_prev = warm.Lambda_prev.data();
      double* L0 = out.Lambda.data();
      for (std::size_t k = solved; k < n; ++k) {
        const ContactKey key = keys[k];
        const ContactRows& r = rows[k];
        double* L = L0 + r.row;
        if (is_ground_key(key)) {
          const bool last_step = prev_step[key] == warm.step_count - 1;
          const double* L_prev = Lambda_prev + 3 * key;
          if (r.nrows == 3 && last_step) {
            L[0] = L_prev[0];
            L[1] = L_prev[1];
            L[2] = L_prev[2];
          } else {
            for (int j = 0; j < r.nrows; ++j) L[j] = last_step ? L_prev[j] : 0.0;
          }
        } else {
          const WarmStartStore::Entry* w = find_warm(warm, key);
          for (int j = 0; j < r.nrows; ++j) L[j] = w ? w->Lambda[j] : 0.0;
        }
      }
    }
    if (opt.predictive_contacts) {
      s.gap_offset.resize(out.active.size());
      double* offset = s.gap_offset.data();
      const ContactPoint* active = out.active.data();
      for (std::size_t k = 0; k < out.active.size(); ++k) {  // resting contacts get none
        const double g = active[k].g;
        offset[k] = resting(opt, g) ? 0.0 : std::max(g / dt, -opt.max_correction_speed);
      }
    }
    s.delassus.setup(s.joints, out.active.data(), out.W.data(), out.rows.data(),
                     static_cast<int>(out.active.size()), s.u_free,
                     opt.predictive_contacts ? s.gap_offset.data() : nullptr,
                     implicit_damping(in, out) ? &s.damping : nullptr);
    clock.lap(Stage::Assembly);
    const SolveResult r = s.solver.solve(s.delassus, out.rows.data(),
                                         static_cast<int>(out.rows.size()), Lambda, gamma, opt);
    sr.converged = r.converged;
    sr.used_fallback = sr.used_fallback || r.used_fallback;
    sr.iterations += r.iterations;
    sr.chord_steps += r.chord_steps;
    sr.residual = r.residual;

    // 6. velocities
    s.delassus.velocity(Lambda, out.u_E);
    clock.lap(Stage::Solve);

    if (!opt.predictive_contacts || round == 2) break;
    const std::size_t before = out.active.size();
    solved = before;
    auto add_violated = [&](const std::vector<ContactPoint>& cand,
                            const std::vector<ForceDirections>& W) {
      for (std::size_t k = 0; k < cand.size(); ++k) {
        const ContactPoint& cp = cand[k];
        // The gap test first: the active-set look-up (a search for obstacle contacts) only
        // for the contacts u_E drives through the surface.
        if (!(cp.g + dt * W[k].w_N.dot(out.u_E.segment<6>(6 * cp.link)) <= opt.activation_tol))
          continue;
        const ContactKey key = contact_key(cp);
        const bool active = is_ground_key(key) ? s.is_active[key] != 0 : in_active(out, key);
        if (!active) {
          out.active.push_back(cp);
          out.W.push_back(W[k]);
        }
      }
    };
    add_violated(s.ground_candidates, s.ground_W);
    add_violated(s.candidates, s.candidate_W);
    if (out.active.size() == before) break;
    number_rows(opt, before, out, s);
  }
  s.delassus.add_damping_torques(dt, out.joint_torque.data());
  return sr;
}

// The step's impulses into the warm-start store, and the contact forces for display.
void store_impulses(const StepInput& in, StepOutput& out, WarmStartStore& warm, StepScratch& s) {
  // Through locals and scalar stores: Eigen's packet stores may alias anything, the vectors'
  // members too, and so may a char store (is_active, reset after the loop).
  const std::size_t n = out.active.size();
  const ContactPoint* active = out.active.data();
  const ContactRows* rows = out.rows.data();
  const ContactKey* keys = out.active_key.data();
  const double* Lambda = out.Lambda.data();
  double* Lambda_prev = warm.Lambda_prev.data();
  long* prev_step = warm.Lambda_prev_step.data();
  const long step = warm.step_count;
  const double dt = in.dt;
  out.forces.resize(n);
  ContactForce* forces = out.forces.data();
  warm.warm_next.clear();
  for (std::size_t k = 0; k < n; ++k) {
    const ContactPoint& cp = active[k];
    const ContactRows& r = rows[k];
    const ContactKey key = keys[k];
    const double* L = Lambda + r.row;
    if (is_ground_key(key)) {
      double* L_prev = Lambda_prev + 3 * key;
      const bool friction = r.nrows == 3;
      L_prev[0] = L[0];
      L_prev[1] = friction ? L[1] : 0.0;
      L_prev[2] = friction ? L[2] : 0.0;
      prev_step[key] = step;
    } else {
      WarmStartStore::Entry w;
      w.key = key;
      for (int j = 0; j < r.nrows; ++j) w.Lambda[j] = L[j];
      warm.warm_next.push_back(w);
    }
    ContactForce& f = forces[k];
    f.link = cp.link;
    f.target = cp.target;
    f.point = cp.point;
    f.normal_force = cp.normal * (L[0] / dt);
    if (r.nrows == 3)
      f.friction_force = (cp.t1 * L[1] + cp.t2 * L[2]) / dt;
    else
      f.friction_force.setZero();
  }
  char* is_active = s.is_active.data();
  for (std::size_t k = 0; k < n; ++k)
    if (is_ground_key(keys[k])) is_active[keys[k]] = 0;
  // Insertion sort: the active list is link-major already, so this is about linear.
  for (std::size_t a = 1; a < warm.warm_next.size(); ++a)
    for (std::size_t b = a; b > 0 && warm.warm_next[b].key < warm.warm_next[b - 1].key; --b)
      std::swap(warm.warm_next[b], warm.warm_next[b - 1]);
  warm.warm.swap(warm.warm_next);
}

// 7. end point: q_E = q_M + dt/2 F(q_M) u_E, quaternions normalised, joints projected.
// Returns the largest joint gap at q_E.
double stage_end_point(const StepInput& in, State& state, StepOutput& out, StepScratch& s) {
  advance(in.model, out.q_M, out.u_E, 0.5 * in.dt, state.q);
  normalize_quaternions(in.model, state.q);
  state.u = out.u_E;
  state.t += in.dt;
  if (in.opt.joint_projection)
    return project_joints(in.model, in.opt.joint_projection_iterations, state.q, out.P_E, s);
  link_poses(in.model, state.q, out.P_E.data());
  return max_joint_gap(in.model, out.P_E.data());
}

// Diagnostics at q_E: the smallest gap of any contact.
double min_gap_at_end(const StepInput& in, StepOutput& out, const StepScratch& s) {
  const Model& model = in.model;
  double g_min = std::numeric_limits<double>::infinity();
  if (model.has_ground)
    for (int i = 0; i < model.n; ++i)
      g_min = std::min(
          {g_min, ground_gap(model, out.P_E[i], i, true), ground_gap(model, out.P_E[i], i, false)});
  if (in.detects()) {
    // Only the candidates at q_M can touch at q_E: the margin covers the motion of a step. A
    // pair is asked again only if it may touch: its smallest gap at q_M less twice the farthest
    // a point of its link moves from q_M to q_E (dt/2 u_E; the joint projection's ~1e-7 m in
    // the 1e-5 m slack) is at most 0 (the narrow phase at margin 0 reports nothing farther).
    // Issue 29: that narrow phase again was 26 % of a rubble step.
    out.candidates_E.clear();
    const int n_pairs = static_cast<int>(s.candidates.size());
    const ContactPoint* pairs = s.candidates.data();
    for (int k = 0; k < n_pairs; ++k) {
      const ContactPoint& c = pairs[k];
      if (is_ground_target(c.target)) continue;
      bool seen = false;  // each pair once, as ObstacleDetector::detect_pairs
      for (int b = k - 1; b >= 0 && pairs[b].link == c.link && !seen; --b)
        seen = pairs[b].target == c.target;
      if (seen) continue;
      double g_M = c.g;
      for (int b = k + 1; b < n_pairs && pairs[b].link == c.link; ++b)
        if (pairs[b].target == c.target) g_M = std::min(g_M, pairs[b].g);
      const LinkBody& body = model.body(c.link);
      const double travel = 0.5 * in.dt *
                            (out.u_E.segment<3>(6 * c.link).norm() +
                             out.u_E.segment<3>(6 * c.link + 3).norm() * (body.L_GS + body.L_SC));
      if (g_M - 2.0 * travel - 1e-5 > 0.0) continue;
      in.detector->detect_pair(out.P_E[c.link], c.link, c.target, 0.0, out.candidates_E);
    }
    for (const ContactPoint& cp : out.candidates_E) g_min = std::min(g_min, cp.g);
  }
  return g_min;
}

}  // namespace

void step(const Model& model, const StepOptions& opt, double dt, ObstacleDetector* detector,
          State& state, Workspace& ws, StepReport& report, const StepHooks& hooks) {
  const StepInput in{model, opt, dt, detector};
  StepOutput& out = ws.out;
  WarmStartStore& warm = ws.warm;
  StepScratch& s = ws.scratch;
  StageClock clock(hooks.stage_times);
  GaitController gait;
  Controller& controller = hooks.controller ? *hooks.controller : gait;

  stage_midpoint(in, state, out);                      // 1.
  stage_smooth_forces(in, state, controller, out, s);  // 2.
  clock.lap(Stage::Smooth);
  stage_joints(in, out, s);  // 3.
  clock.lap(Stage::Joints);
  stage_contacts(in, state, out, s);  // 4.
  clock.lap(Stage::Detection);
  report.contact_limit_link = -1;
  std::fill(s.link_contacts.begin(), s.link_contacts.end(), 0);
  for (const ContactPoint& cp : out.active)
    if (++s.link_contacts[cp.link] > kMaxContactsPerLink) report.contact_limit_link = cp.link;
  if (report.contact_limit_link >= 0) {  // stop here: the state is still q_A, u_A
    report.contact_limit_count = s.link_contacts[report.contact_limit_link];
    report.t = state.t;
    return;
  }
  const SolveResult sr = stage_contact_problem(in, clock, out, warm, s);  // 5., 6.

  report.converged = sr.converged;
  report.command_kind = out.joint_command_kind;
  report.joint_command = out.joint_command.data();
  report.joint_torque = out.joint_torque.data();
  report.used_fallback = sr.used_fallback;
  report.iterations = sr.iterations;
  report.chord_steps = sr.chord_steps;
  report.residual = sr.residual;
  int n_ground = 0;
  for (const ContactPoint& cp : out.active) n_ground += cp.target < 0 ? 1 : 0;
  report.active_ground = n_ground;
  report.active_obstacle = static_cast<int>(out.active.size()) - n_ground;

  store_impulses(in, out, warm, s);
  report.joint_gap = stage_end_point(in, state, out, s);  // 7.
  clock.lap(Stage::EndPoint);
  report.min_gap = min_gap_at_end(in, out, s);
  clock.lap(Stage::Diagnostics);
  report.t = state.t;
  ++warm.step_count;
}

}  // namespace snake
