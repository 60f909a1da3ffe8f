#include "base/stop_signals.hpp"

namespace snake::io {

namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}
}  // namespace

std::atomic<bool>& stop_flag() { return g_stop; }

int stop_signal() { return g_signal.load(); }

void clear_stop() {
  g_stop.store(false);
  g_signal.store(0);
}

StopSignalScope::StopSignalScope(bool restore) : restore_(restore) {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

StopSignalScope::~StopSignalScope() {
  if (!restore_) return;
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

}  // namespace snake::io
