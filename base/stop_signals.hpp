// SIGINT and SIGTERM as a stop flag a run polls between steps: a run stopped this way finishes
// its outputs as interrupted and the command line exits 128 + the signal (README, "Exit
// codes"). The one handler of the command line (installed for the whole process) and of the
// Python module's snakesim.run (installed for one call, the previous handlers restored after).
#pragma once

#include <signal.h>

#include <atomic>

namespace snake::io {

/// The flag the handler sets; a run's interrupt.
std::atomic<bool>& stop_flag();
/// The signal that set stop_flag() (0 when none did).
int stop_signal();
/// Clears the flag and the signal (before a new run in the same process).
void clear_stop();

/// Installs the handler for SIGINT and SIGTERM (SA_RESTART). With `restore`, the handlers
/// found are put back when the scope ends.
class StopSignalScope {
 public:
  explicit StopSignalScope(bool restore = true);
  ~StopSignalScope();
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;

 private:
  bool restore_;
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace snake::io
