#include "output/ledger_writers.hpp"

#include <algorithm>

#include "base/csv_number.hpp"
#include "engine/dynamics.hpp"
#include "engine/run.hpp"

namespace snake::io {

// ---- contacts.csv --------------------------------------------------------------------------

ContactRow contact_row(const ContactImpulse& last, const Vec3& P_N, const Vec3& P_T, double T) {
  ContactRow r;
  r.link = last.link;
  r.target = last.target;
  r.point = last.point;
  const double P = P_N.norm();
  r.normal = P > 0.0 ? Vec3(P_N / P) : last.normal;
  r.fn = P / T;
  r.ft = P_T / T;
  r.gap = last.gap;
  r.mode = last.mode;
  return r;
}

ContactWriter::ContactWriter(std::string path, double rate) : CsvWriter(std::move(path), rate) {}

Columns ContactWriter::columns() {
  Columns c{{"t", "s", "end of the sample interval (the previous sample's t to t)"},
            {"link", "", "link, 1-based (1 = tail)"},
            {"target", "", "ground_front, ground_rear, obstacle_J or terrain_K (1-based)"}};
  for (const char* a : {"x", "y", "z"})
    c.push_back(
        {a, "m",
         std::string(a) + " of the contact point in I (the contact's last step in the interval)"});
  for (const char* a : {"nx", "ny", "nz"})
    c.push_back(
        {a, "1", "component of the unit normal (towards the link) of the summed normal impulse"});
  c.push_back({"fn", "N", "normal impulse summed over the interval, divided by its length"});
  for (const char* a : {"ft_x", "ft_y", "ft_z"})
    c.push_back({a, "N", "friction impulse summed over the interval, divided by its length, in I"});
  c.push_back({"gap", "m", "gap g(q_M) of the contact's last step in the interval"});
  c.push_back({"mode", "", "stick, slip or open (no normal impulse) in the contact's last step"});
  return c;
}

void ContactWriter::on_start(const Model& model, const Options&, const State& s) {
  const std::size_t per_step = 8 * static_cast<std::size_t>(model.n) + 16;  // as StepLedger
  sums_.clear();
  sums_.reserve(2 * per_step);
  pending_.clear();
  pending_.reserve(per_step);
  line_.reserve(11, 64);  // t, link, target, 11 numbers, mode
  t_last_ = s.t;
  open(columns());
}

void ContactWriter::add(double fraction) {
  if (!(fraction > 0.0)) return;
  auto from = sums_.begin();
  for (const ContactImpulse& c : pending_) {
    // The step's contacts come mostly in key order: search on from the last one found.
    if (from != sums_.begin() && (from - 1)->id >= c.id) from = sums_.begin();
    auto it = std::lower_bound(from, sums_.end(), c.id,
                               [](const Sum& a, ContactKey k) { return a.id < k; });
    if (it == sums_.end() || it->id != c.id) {
      it = sums_.insert(it, Sum{});
      it->id = c.id;
    }
    it->P_N += fraction * c.Lambda_N * c.normal;
    it->P_T += fraction * c.Lambda_T;
    it->last = c;
    from = it + 1;
  }
}

void ContactWriter::on_ledger(const Model&, const State&, const StepLedger& l) {
  add(split_.begin(l.t_A, l.t_E));
  pending_ = l.contacts;  // within the reserved capacity, like the step's own buffers
}

void ContactWriter::on_sample(const Model&, const State& s, const std::vector<ContactForce>&) {
  add(split_.take(s.t));
  const double T = s.t - t_last_;
  t_last_ = s.t;
  if (writable() && T > 0.0) {
    for (const Sum& sum : sums_) {
      const ContactRow c = contact_row(sum.last, sum.P_N, sum.P_T, T);
      line_.clear();
      line_.number(s.t);
      line_.put(',');
      line_.integer(c.link + 1);
      line_.put(',');
      char name[kTargetNameChars];
      line_.text({name, static_cast<std::size_t>(write_target_name(name, c.target) - name)});
      for (int k = 0; k < 3; ++k) line_.field(c.point(k));
      for (int k = 0; k < 3; ++k) line_.field(c.normal(k));
      line_.field(c.fn);
      for (int k = 0; k < 3; ++k) line_.field(c.ft(k));
      line_.field(c.gap);
      line_.put(',');
      line_.text(contact_mode_name(c.mode));
      line_.put('\n');
      if (!write_row(line_.view())) break;
    }
  }
  sums_.clear();
}

// ---- energy.csv ----------------------------------------------------------------------------

EnergyWriter::EnergyWriter(std::string path, double rate) : CsvWriter(std::move(path), rate) {}

Columns EnergyWriter::columns() {
  return {
      {"t", "s", "time of the sample"},
      {"kinetic", "J", "kinetic energy 1/2 u^T M u"},
      {"potential", "J", "potential energy of gravity -sum_i m_i g . r_Gi"},
      {"actuator_work", "J", "net work of the joint torques from t = 0: sum dt u_mid^T tau_C"},
      {"actuator_energy", "J", "sum dt sum_j |tau_j rate_j| from t = 0 (both axes of every joint)"},
      {"friction_loss", "J", "-sum Lambda_T . gamma_T,mid from t = 0 (contact friction)"},
      {"impact_loss", "J", "-sum Lambda_N gamma_N,mid from t = 0 (normal impulses)"},
      {"balance_error", "J",
       "kinetic + potential - (kinetic + potential at t = 0) - actuator_work + friction_loss + "
       "impact_loss"}};
}

void EnergyWriter::on_start(const Model& model, const Options&, const State& s) {
  energy_start_ = kinetic_energy(model, s.u) + potential_energy(model, s.q);
  std::fill(sum_, sum_ + 4, 0.0);
  std::fill(pending_, pending_ + 4, 0.0);
  line_.reserve(8, 1);
  open(columns());
}

void EnergyWriter::add(double fraction) {
  if (!(fraction > 0.0)) return;
  for (int k = 0; k < 4; ++k) sum_[k] += fraction * pending_[k];
}

void EnergyWriter::on_ledger(const Model&, const State&, const StepLedger& l) {
  add(split_.begin(l.t_A, l.t_E));
  pending_[0] = l.actuator_work;
  pending_[1] = l.actuator_energy;
  pending_[2] = l.friction_loss;
  pending_[3] = l.impact_loss;
}

void EnergyWriter::on_sample(const Model& model, const State& s, const std::vector<ContactForce>&) {
  add(split_.take(s.t));
  if (!writable()) return;
  const double T = kinetic_energy(model, s.u), V = potential_energy(model, s.q);
  line_.clear();
  line_.number(s.t);
  line_.field(T);
  line_.field(V);
  for (double x : sum_) line_.field(x);
  line_.field(balance_error(T, V, energy_start_, sum_[0], sum_[2], sum_[3]));
  line_.put('\n');
  write_row(line_.view());
}

}  // namespace snake::io
