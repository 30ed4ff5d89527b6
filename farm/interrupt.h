// SIGINT/SIGTERM while a job runs: the handler only records the signal and wakes the scheduler's poll()
// through a self-pipe; the scheduler then stops its workers, sweeps temporary files and journals the
// interruption. Installed for the lifetime of an InterruptGuard; the previous handlers come back after.
#pragma once

#include <signal.h>

namespace bulbfarm::farm {

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  static bool interrupted();
  static int signal_number();  // 0 if none
  static int wake_fd();        // readable once a signal arrived (for poll)

 private:
  struct sigaction old_int_ {
  }, old_term_{}, old_pipe_{};
};

}  // namespace bulbfarm::farm
