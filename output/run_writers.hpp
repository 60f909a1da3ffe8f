// Observers that write a run's outputs (README.md, "Outputs"): trajectory.csv and events.csv,
// each a CsvWriter (output/csv_writer.hpp: temporary name, renamed when the run ends; a write error
// raises the failure flag, so the run loop polling it stops at once), and summary.json's status.
#pragma once

#include <string>
#include <vector>

#include "engine/run.hpp"
#include "output/csv_writer.hpp"

namespace snake::io {

/// trajectory.csv: t,x_cg,y_cg,z_cg, then x_i,y_i,z_i,e0_i,e1_i,e2_i,e3_i for i = 1..n,
/// one row per sample at `rate` Hz, numbers with 17 significant digits. With `velocities`,
/// then vx_i,vy_i,vz_i (v_Gi in I) and omega1_i,omega2_i,omega3_i (omega_i in B_i) for i = 1..n.
class TrajectoryWriter : public CsvWriter {
 public:
  TrajectoryWriter(std::string path, double rate, bool velocities = false);
  static Columns columns(const Model& model, bool velocities);
  void on_start(const Model& model, const Options&, const State&) override;
  void on_sample(const Model& model, const State& s, const std::vector<ContactForce>&) override;
  long rows() const { return rows_; }

 private:
  bool velocities_;
  long rows_ = 0;
};

/// events.csv: t,kind,link,target (link 1-based, target ground_front | ground_rear |
/// obstacle_J | terrain_K).
class EventWriter : public CsvWriter {
 public:
  explicit EventWriter(std::string path);
  static Columns columns();
  void on_start(const Model&, const Options&, const State&) override;
  void on_event(const Event& e) override;
  long count() const { return count_; }

 private:
  long count_ = 0;
};

/// summary.json's `status`: "ok" only when the run completed and every step converged to
/// StepOptions::tolerance, "unconverged" when it completed with unconverged steps, else "stopped".
const char* run_status(const RunResult& r);

/// With reason WriteFailed, summary.json's `write_error` {file, errno, message} says which
/// output failed (output/run_folder.hpp builds summary.json).
struct WriteFailure {
  std::string file;
  int error_number = 0;
  std::string message;
};

}  // namespace snake::io
