// Observers that write a run's outputs (README.md, "Outputs"): trajectory.csv, events.csv and
// summary.json. Each writes to a temporary name and renames when the run ends, whatever the
// reason, so the files always hold complete rows up to the moment the run stopped. A write error
// raises the failure flag (when one is given), so the run loop polling it stops at once.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "engine/run.hpp"
#include "io/csv_number.hpp"
#include "io/output_file.hpp"

namespace snake::io {

/// trajectory.csv: t,x_cg,y_cg,z_cg, then x_i,y_i,z_i,e0_i,e1_i,e2_i,e3_i for i = 1..n,
/// one row per sample at `rate` Hz, numbers with 17 significant digits. With `velocities`,
/// then vx_i,vy_i,vz_i (v_Gi in I) and omega1_i,omega2_i,omega3_i (omega_i in B_i) for i = 1..n.
class TrajectoryWriter : public RunObserver {
 public:
  TrajectoryWriter(std::string path, double rate, bool velocities = false);
  double sample_rate() const override { return rate_; }
  void on_start(const Model& model, const Options&, const State&) override;
  void on_sample(const Model& model, const State& s, const std::vector<ContactForce>&) override;
  void on_finish(const Model&, const State&, const RunResult&) override;
  /// Raised when the file cannot be created or written (io/output_file.hpp).
  void set_failure_flag(std::atomic<bool>* f) {
    file_.set_failure_flag(f);
    flag_ = f;
  }
  const std::string& error() const { return error_; }
  int error_number() const { return file_.error_number(); }
  long rows() const { return rows_; }

 private:
  std::string path_;
  double rate_;
  bool velocities_;
  OutputFile file_;
  std::string error_;
  CsvRow line_;
  std::atomic<bool>* flag_ = nullptr;
  long rows_ = 0;
};

/// events.csv: t,kind,link,target (link 1-based, target ground_front | ground_rear | obstacle_J).
class EventWriter : public RunObserver {
 public:
  explicit EventWriter(std::string path);
  void on_start(const Model&, const Options&, const State&) override;
  void on_event(const Event& e) override;
  void on_finish(const Model&, const State&, const RunResult&) override;
  void set_failure_flag(std::atomic<bool>* f) {
    file_.set_failure_flag(f);
    flag_ = f;
  }
  const std::string& error() const { return error_; }
  int error_number() const { return file_.error_number(); }
  long count() const { return count_; }

 private:
  std::string path_;
  OutputFile file_;
  std::string error_;
  std::atomic<bool>* flag_ = nullptr;
  long count_ = 0;
};

/// summary.json's `status`: "ok" only when the run completed and every step converged to
/// Options::tolerance, "unconverged" when it completed with unconverged steps, else "stopped".
const char* run_status(const RunResult& r);

/// summary.json: the contract's fields (steps, wall_seconds, max_penetration, max_joint_gap,
/// solver.{max_residual, mean_iterations, max_iterations, unconverged_steps, fallback_steps},
/// cg_start, cg_end) plus status, stop_reason, message, t_end, distance and mean speed, and
/// solver.{longest_unconverged_run, max_residual_t} (the end time of the worst step).
/// With reason WriteFailed, `write_error` {file, errno, message} says which output failed.
struct WriteFailure {
  std::string file;
  int error_number = 0;
  std::string message;
};
std::string summary_json(const Model& model, const Options& opt, const RunResult& r,
                         const std::string& scene_path,
                         const WriteFailure* write_failure = nullptr);

}  // namespace snake::io
