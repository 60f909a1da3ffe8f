// joints.csv: t, then for each joint j = 1..n-1 alpha_h_j, alpha_v_j (measured cardan angles,
// eq. 53), alpha_h_ref_j, alpha_v_ref_j (the gait's references at the row's own t, eq. 63),
// tau_h_j, tau_v_j (the PD torques of eqs. 61-62 at the row's state and references) [rad, N m].
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "engine/kinematics.hpp"
#include "engine/run.hpp"
#include "io/csv_number.hpp"
#include "io/output_file.hpp"

namespace snake::io {

class JointWriter : public RunObserver {
 public:
  JointWriter(std::string path, double rate);
  double sample_rate() const override { return rate_; }
  void on_start(const Model& model, const Options&, const State&) override;
  void on_sample(const Model& model, const State& s, const std::vector<ContactForce>&) override;
  void on_finish(const Model&, const State&, const RunResult&) override;
  const std::string& error() const { return error_; }
  int error_number() const { return file_.error_number(); }
  /// Raised when a write fails (the run then stops; see io/output_file.hpp).
  void set_failure_flag(std::atomic<bool>* f) { file_.set_failure_flag(f); }

 private:
  std::string path_;
  double rate_;
  OutputFile file_;
  std::string error_;
  CsvRow line_;
  std::vector<LinkPose> poses_;
};

}  // namespace snake::io
