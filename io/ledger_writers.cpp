#include "io/ledger_writers.hpp"

#include <algorithm>

#include "engine/dynamics.hpp"
#include "engine/run.hpp"
#include "io/csv_number.hpp"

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

ContactWriter::ContactWriter(std::string path, double rate) : path_(std::move(path)), rate_(rate) {}

void ContactWriter::on_start(const Model& model, const Options&, const State& s) {
  const std::size_t per_step = 8 * static_cast<std::size_t>(model.n) + 16;  // as StepLedger
  sums_.clear();
  sums_.reserve(2 * per_step);
  pending_.clear();
  pending_.reserve(per_step);
  line_.reserve(11, 64);  // t, link, target, 11 numbers, mode
  t_last_ = s.t;
  if (file_.open(path_, error_))
    file_.write("t,link,target,x,y,z,nx,ny,nz,fn,ft_x,ft_y,ft_z,gap,mode\n");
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
  if (file_.is_open() && !file_.failed() && T > 0.0) {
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
      if (!file_.write(line_.view())) break;
    }
  }
  sums_.clear();
}

void ContactWriter::on_finish(const Model&, const State&, const RunResult&) {
  if (file_.is_open()) file_.commit(error_);
}

// ---- energy.csv ----------------------------------------------------------------------------

EnergyWriter::EnergyWriter(std::string path, double rate) : path_(std::move(path)), rate_(rate) {}

void EnergyWriter::on_start(const Model& model, const Options&, const State& s) {
  energy_start_ = kinetic_energy(model, s.u) + potential_energy(model, s.q);
  std::fill(sum_, sum_ + 4, 0.0);
  std::fill(pending_, pending_ + 4, 0.0);
  line_.reserve(8, 1);
  if (file_.open(path_, error_))
    file_.write(
        "t,kinetic,potential,actuator_work,actuator_energy,friction_loss,impact_loss,"
        "balance_error\n");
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
  if (!file_.is_open() || file_.failed()) return;
  const double T = kinetic_energy(model, s.u), V = potential_energy(model, s.q);
  line_.clear();
  line_.number(s.t);
  line_.field(T);
  line_.field(V);
  for (double x : sum_) line_.field(x);
  line_.field(balance_error(T, V, energy_start_, sum_[0], sum_[2], sum_[3]));
  line_.put('\n');
  file_.write(line_.view());
}

void EnergyWriter::on_finish(const Model&, const State&, const RunResult&) {
  if (file_.is_open()) file_.commit(error_);
}

}  // namespace snake::io
