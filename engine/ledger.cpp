#include "engine/ledger.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/control.hpp"
#include "engine/dynamics.hpp"

namespace snake {

const char* contact_mode_name(ContactMode m) {
  switch (m) {
    case ContactMode::Open:
      return "open";
    case ContactMode::Stick:
      return "stick";
    case ContactMode::Slip:
      return "slip";
  }
  return "open";
}

StepLedger::StepLedger(const Model& model) {
  contacts.reserve(8 * model.n + 16);
  impulses.reserve(8 * model.n + 16);
}

namespace {

// LedgerTotals' source of a contact: 0 the ground and the terrain, 1 + j obstacle j.
std::size_t impulse_source(int target) {
  return target < 0 ? 0 : 1 + static_cast<std::size_t>(target);
}

}  // namespace

void step_ledger(const Model& model, const RunOptions& opt, const StepOutput& step, double t_A,
                 double dt, StepLedger& out, bool with_contacts) {
  out.t_A = t_A;
  out.t_E = t_A + dt;
  // Actuator work and energy: the joint torques the step applied (StepOutput::joint_torque:
  // the PD law at q_M, u_A, t_M for references, or a controller's own torques) times the joint
  // rates at u_mid.
  double work = 0.0, energy = 0.0;
  for (int i = 0; i + 1 < model.n; ++i) {
    const LinkPose& P_i = step.P_M[static_cast<std::size_t>(i)];
    const LinkPose& P_n = step.P_M[static_cast<std::size_t>(i + 1)];
    const JointCommand& tq = step.joint_torque[static_cast<std::size_t>(i)];
    const Vec3 w_i = 0.5 * (step.u_A.segment<3>(6 * i + 3) + step.u_E.segment<3>(6 * i + 3));
    const Vec3 w_n =
        0.5 * (step.u_A.segment<3>(6 * (i + 1) + 3) + step.u_E.segment<3>(6 * (i + 1) + 3));
    const JointRates rate = joint_rates(P_i, P_n, w_i, w_n);
    const double p_h = tq.h * rate.rate_h, p_v = tq.v * rate.rate_v;
    work += p_h + p_v;
    energy += std::abs(p_h) + std::abs(p_v);
  }
  out.actuator_work = work * dt;
  out.actuator_energy = energy * dt;

  // Contacts: their impulses and the work of those on u_mid. Filled in place (resize within
  // the reserved capacity), every field of every entry written. Without the contact list only
  // the impulses and the work are computed (the same expressions: the same bytes).
  double friction = 0.0, impact = 0.0;
  const double v_stick = opt.stick_velocity;
  // slip_speed <= v_stick decided from the squared speed when it lies clearly on one side
  // (hypot is within an ulp of the exact speed, the squared sum within a few), so the mode is
  // the same as hypot's everywhere and hypot is called only near the threshold.
  const bool v2_normal = v_stick > 1e-150 && v_stick < 1e150;
  const double v2_low = 0.81 * v_stick * v_stick, v2_high = 1.21 * v_stick * v_stick;
  // The step's arrays through local pointers (the stores into out.contacts would otherwise make
  // every vector's size and data be read again for each contact).
  const std::size_t n_active = step.active.size();
  out.with_contacts = with_contacts;
  out.contacts.resize(with_contacts ? n_active : 0);
  out.impulses.resize(n_active);
  ContactImpulse* const contacts = out.contacts.data();
  SourceImpulse* const impulses = out.impulses.data();
  const ContactPoint* const active = step.active.data();
  const ForceDirections* const Ws = step.W.data();
  const ContactRows* const rows = step.rows.data();
  const ContactKey* const keys = step.active_key.data();
  const double* const Lambda = step.Lambda.data();
  const double *const u_A = step.u_A.data(), *const u_E = step.u_E.data();
  for (std::size_t k = 0; k < n_active; ++k) {
    const ContactPoint& cp = active[k];
    const ForceDirections& W = Ws[k];
    const ContactRows& r = rows[k];
    const Vec6 uA = Eigen::Map<const Vec6>(u_A + 6 * cp.link),
               uE = Eigen::Map<const Vec6>(u_E + 6 * cp.link);
    const Vec6 u_mid = 0.5 * (uA + uE);
    const double Lambda_N = Lambda[r.row];
    impact -= Lambda_N * W.w_N.dot(u_mid);
    Vec3 Lambda_T = Vec3::Zero();
    if (r.nrows == 3) {
      const double L1 = Lambda[r.row + 1], L2 = Lambda[r.row + 2];
      Lambda_T = cp.t1 * L1 + cp.t2 * L2;
      friction -= L1 * W.w_T1.dot(u_mid) + L2 * W.w_T2.dot(u_mid);
    }
    SourceImpulse& s = impulses[k];
    s.P = cp.normal * Lambda_N + Lambda_T;
    s.source = impulse_source(cp.target);
    if (!with_contacts) continue;
    ContactImpulse& c = contacts[k];
    c.id = keys[k];
    c.link = cp.link;
    c.target = cp.target;
    c.point = cp.point;
    c.normal = cp.normal;
    c.gap = cp.g;
    c.Lambda_N = Lambda_N;
    c.Lambda_T = Lambda_T;
    bool stick = false;
    if (r.nrows == 3 && Lambda_N > 0.0) {
      const double g1 = W.w_T1.dot(uE), g2 = W.w_T2.dot(uE);
      const double s2 = g1 * g1 + g2 * g2;
      if (v2_normal && s2 <= v2_low)
        stick = true;
      else if (v2_normal && s2 >= v2_high)
        stick = false;
      else
        stick = std::hypot(g1, g2) <= v_stick;
    }
    if (!(Lambda_N > 0.0))
      c.mode = ContactMode::Open;
    else if (stick)
      c.mode = ContactMode::Stick;
    else
      c.mode = ContactMode::Slip;
  }
  out.friction_loss = friction;
  out.impact_loss = impact;
}

double StepSplit::begin(double t_A, double t_E) {
  const double rest = 1.0 - done_;
  t_A_ = t_A;
  t_E_ = t_E;
  done_ = 0.0;
  return rest;
}

double StepSplit::take(double t_s) {
  if (done_ >= 1.0) return 0.0;
  // A sample at (or within rounding of) the step end takes all that is left.
  const double upto = t_s >= t_E_ - 1e-9 * (t_E_ - t_A_)
                          ? 1.0
                          : std::clamp((t_s - t_A_) / (t_E_ - t_A_), done_, 1.0);
  const double f = upto - done_;
  done_ = upto;
  return f;
}

double cost_of_transport(const Model& model, double actuator_energy, double horizontal_distance) {
  const double total_mass = model.total_mass();  // sum of the link masses
  const double weight_distance = total_mass * model.gravity.norm() * horizontal_distance;
  return weight_distance > 0.0 ? actuator_energy / weight_distance
                               : std::numeric_limits<double>::quiet_NaN();
}

double balance_error(double kinetic, double potential, double energy_start, double actuator_work,
                     double friction_loss, double impact_loss) {
  return kinetic + potential - energy_start - actuator_work + friction_loss + impact_loss;
}

void LedgerTotals::on_start(const Model& model, const Options&, const State& s) {
  kinetic_start = kinetic = kinetic_energy(model, s.u);
  potential_start = potential = potential_energy(model, s.q);
  actuator_work = actuator_energy = friction_loss = impact_loss = 0.0;
  balance_error = max_balance_error = 0.0;
  const std::size_t sources = 1 + model.obstacles.size();
  impulse.assign(sources, Vec3::Zero());
  horizontal_impulse.assign(sources, 0.0);
}

void LedgerTotals::on_ledger(const Model& model, const State& s, const StepLedger& l) {
  actuator_work += l.actuator_work;
  actuator_energy += l.actuator_energy;
  friction_loss += l.friction_loss;
  impact_loss += l.impact_loss;
  kinetic = kinetic_energy(model, s.u);
  potential = potential_energy(model, s.q);
  balance_error = snake::balance_error(kinetic, potential, kinetic_start + potential_start,
                                       actuator_work, friction_loss, impact_loss);
  max_balance_error = std::max(max_balance_error, std::abs(balance_error));
  for (const SourceImpulse& c : l.impulses) {
    impulse[c.source] += c.P;
    horizontal_impulse[c.source] += c.P.head<2>().norm();
  }
}

}  // namespace snake
