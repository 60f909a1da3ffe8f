// A RunObserver that drives io::Progress (a bar on a terminal, plain lines otherwise).
#pragma once

#include <chrono>
#include <cstdio>

#include "apps/progress.hpp"
#include "engine/run.hpp"

namespace snake::app {

class ProgressObserver : public RunObserver {
 public:
  ProgressObserver(double duration, io::ProgressMode mode)
      : progress_(duration, stderr, mode), t0_(std::chrono::steady_clock::now()) {}
  void on_step(const Model&, const State& s, const StepReport&) override {
    if (++count_ % 64 != 0) return;  // the clock is read every 64 steps
    progress_.update(s.t, wall());
  }
  void on_finish(const Model&, const State& s, const RunResult&) override {
    progress_.finish(s.t, wall());
  }

 private:
  double wall() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  io::Progress progress_;
  std::chrono::steady_clock::time_point t0_;
  long count_ = 0;
};

}  // namespace snake::app
