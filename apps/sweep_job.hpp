// The sweep's case runner: runs one job (a case's repeat) of a sweep plan in this process.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "apps/sweep_pool.hpp"
#include "sweep/sweep_spec.hpp"

namespace snake::app {

struct SweepArgs {
  std::string sweep, out;
  int jobs = 0;
  std::vector<std::string> sets;
  bool keep_runs = false, quiet = false;
  std::string detector = "auto";
};

using SweepClock = std::chrono::steady_clock;

inline double seconds_since(SweepClock::time_point t0) {
  return std::chrono::duration<double>(SweepClock::now() - t0).count();
}

JobOutput run_job(const io::SweepPlan& plan, const SweepArgs& a, long job, int rank);

}  // namespace snake::app
