// The tables of a sweep's output folder (README.md, "Sweeps"): results.csv,
// timing.csv and summary.csv, and reading back the complete rows of an earlier run (resume).
// Everything here is a pure function of the plan and the outcomes, so the files are the same
// bytes whatever the number of threads or MPI ranks that computed them.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "engine/run.hpp"
#include "sweep/sweep_spec.hpp"

namespace snake::io {

/// What one run of a case produced (a results.csv row after the axis columns).
struct CaseOutcome {
  std::string status = "ok";              // ok | unconverged | failed | invalid | error
  std::string stop_reason = "completed";  // stop_reason_name(), or invalid_scene, exception
  double x_cg_end = 0.0, y_cg_end = 0.0;  // [m]
  double distance = 0.0;                  // horizontal CG displacement [m]
  double mean_speed = 0.0;                // distance / t_end [m/s]
  double cost_of_transport = std::numeric_limits<double>::quiet_NaN();  // [-]
  double max_penetration = 0.0;                                         // [m]
  long unconverged_steps = 0;
  long steps = 0;
  std::string message;  // why it failed, else empty
};

/// The outcome of a finished run (status from the stop reason and unconverged steps).
CaseOutcome outcome_of(const RunResult& r);
/// The outcome of a case whose scene did not validate (message: its first error).
CaseOutcome invalid_outcome(const std::vector<std::string>& errors);

/// One job's record as the coordinator keeps it.
struct JobRecord {
  std::string row;  // the results.csv line, no newline
  double wall_seconds = 0.0;
  int rank = 0;
  bool has_timing = false;
};

/// "case,repeat,<axes>,status,stop_reason,x_cg_end,y_cg_end,distance,mean_speed,
/// cost_of_transport,max_penetration,unconverged_steps,steps,message"
std::string results_header(const SweepPlan& plan);
/// The outcome's cells after the axis columns (no newline): numbers with 17 significant
/// digits, nan for missing ones.
std::string outcome_cells(const CaseOutcome& o);
/// The whole row of job (case, repeat) from its outcome cells.
std::string result_row(const SweepPlan& plan, long case_index, int repeat,
                       const std::string& cells);

/// results.csv, timing.csv and summary.csv of the records held (jobs by index case * repeats
/// + repeat, sorted). summary.csv has one row per case whose repeats are all recorded: its
/// axis values, `repeats` (the runs that completed: status ok or unconverged), then mean,
/// std (sample, n - 1; 0 for one run), min and max of distance and of x_cg_end (nan when
/// no run completed), and last `missing` (the case's runs that did not complete: failed,
/// invalid or error).
std::string results_csv(const SweepPlan& plan, const std::map<long, JobRecord>& records);
std::string timing_csv(const std::map<long, JobRecord>& records, const SweepPlan& plan);
std::string summary_csv(const SweepPlan& plan, const std::map<long, JobRecord>& records);

/// Reads the complete rows of an earlier results.csv (and their timing.csv rows) that match
/// this plan exactly (header, case, repeat and axis cells); anything else is dropped.
std::map<long, JobRecord> read_complete_rows(const SweepPlan& plan, const std::string& results_text,
                                             const std::string& timing_text);

/// Splits one CSV line (double-quoted cells with "" escapes).
std::vector<std::string> split_csv(const std::string& line);

}  // namespace snake::io
