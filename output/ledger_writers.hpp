// contacts.csv and energy.csv: the step ledgers (engine/ledger.hpp) summed over sample
// intervals. A step that a sample time cuts is split in proportion to time, so the rows of a
// file add up to the run's totals exactly (the forces integrate to the impulses).
#pragma once

#include <string>
#include <vector>

#include "engine/ledger.hpp"
#include "engine/run.hpp"
#include "output/contact_row.hpp"
#include "output/csv_writer.hpp"

namespace snake::io {

/// The row of `last`'s contact with the impulses P_N, P_T summed over an interval of T [s].
ContactRow contact_row(const ContactImpulse& last, const Vec3& P_N, const Vec3& P_T, double T);

/// contacts.csv: t,link,target,x,y,z,nx,ny,nz,fn,ft_x,ft_y,ft_z,gap,mode: one row per contact
/// active at any step of the sample interval ending at t (rows by contact id: ground contacts
/// of link 1, 2, ... front before rear, then obstacle contacts by link, obstacle, feature).
/// fn n is the summed normal impulse over the interval divided by its length (n its direction;
/// the last step's normal when it is zero), ft the summed friction impulse divided by the
/// length [N]; point, gap and mode are those of the contact's last step in the interval.
class ContactWriter : public CsvWriter {
 public:
  ContactWriter(std::string path, double rate);
  static Columns columns();
  bool wants_ledger() const override { return true; }
  void on_start(const Model& model, const Options&, const State& s) override;
  void on_ledger(const Model&, const State&, const StepLedger& l) override;
  void on_sample(const Model& model, const State& s, const std::vector<ContactForce>&) override;

 private:
  struct Sum {
    ContactKey id = 0;
    Vec3 P_N = Vec3::Zero(), P_T = Vec3::Zero();  // summed impulses in I [N s]
    ContactImpulse last;                          // the contact's last step in the interval
  };
  void add(double fraction);
  // The contacts with a share in the current interval, sorted by key (ground, then link,
  // target, element, feature), emptied at each sample: nothing is sized by link x obstacle
  // pairs, and after the first intervals nothing allocates (the capacity only grows when an
  // interval has more contacts than any before).
  std::vector<Sum> sums_;
  std::vector<ContactImpulse> pending_;  // the last step's contacts
  StepSplit split_;
  double t_last_ = 0.0;  // time of the last sample [s]
};

/// energy.csv: t,kinetic,potential,actuator_work,actuator_energy,friction_loss,impact_loss,
/// balance_error [J]: the energies of the sample's state and the ledger's terms summed from
/// t = 0 to t.
class EnergyWriter : public CsvWriter {
 public:
  EnergyWriter(std::string path, double rate);
  static Columns columns();
  bool wants_ledger() const override { return true; }
  void on_start(const Model& model, const Options&, const State& s) override;
  void on_ledger(const Model&, const State&, const StepLedger& l) override;
  void on_sample(const Model& model, const State& s, const std::vector<ContactForce>&) override;

 private:
  void add(double fraction);
  double energy_start_ = 0.0;
  double sum_[4] = {0, 0, 0, 0};      // actuator work, energy, friction, impact up to now
  double pending_[4] = {0, 0, 0, 0};  // the last step's
  StepSplit split_;
};

}  // namespace snake::io
