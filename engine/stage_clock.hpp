// Optional per-stage timing of a step, for the benchmarks: the stepper laps a StageClock at
// the end of each stage; with no StageTimes attached it does nothing (one branch per lap).
#pragma once

#include <chrono>

namespace snake {

enum class Stage : int {
  Smooth,       // 1.-2. midpoint, smooth forces, control
  Joints,       // 3. W_J, the joint factor, the joint-consistent free velocity
  Detection,    // 4. ground and obstacle contacts at q_M, the active sets and their rows
  Assembly,     // 5. warm start, gap offsets, the chain operator's set-up
  Solve,        // 5.-6. the prox solver, u_E (and the predictive re-checks)
  EndPoint,     // 7. warm-start store, q_E, joint projection
  Diagnostics,  // gaps at q_E
  Count
};

/// Accumulated wall time per stage [s], and the number of steps timed.
struct StageTimes {
  double seconds[static_cast<int>(Stage::Count)] = {};
  long steps = 0;
};

class StageClock {
 public:
  explicit StageClock(StageTimes* times) : times_(times) {
    if (times_) last_ = std::chrono::steady_clock::now();
  }
  void lap(Stage s) {
    if (!times_) return;
    const auto now = std::chrono::steady_clock::now();
    times_->seconds[static_cast<int>(s)] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  ~StageClock() {
    if (times_) ++times_->steps;
  }

 private:
  StageTimes* times_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace snake
