#pragma once
// SIGINT and SIGTERM during a run that writes frames (`s3d convert`, `s3d render`). The
// handler only records the signal; the run asks interrupted() between frames, reads no new
// frame, finishes the frames already in flight (a frame's write in progress always completes),
// removes what it cannot finish (an unclosed video), writes its records and exits with
// interruptExitCode: 128 + the signal, as a shell reports a process the signal killed (130 for
// SIGINT, 143 for SIGTERM). Slurm sends SIGTERM before it kills a preempted or requeued job, so
// such a job leaves whole files only and --resume continues it.

#include <signal.h>

#include <string>

namespace s3d::cli {

// For its lifetime, SIGINT and SIGTERM set the flag that interrupted() reads (sigaction with
// SA_RESTART, so a read or write in progress is not cut short); the dispositions before it are
// restored when it ends. A signal the caller ignores stays ignored (a background job of a
// script that ignores SIGINT). The first signal is kept; later ones change nothing, so the run
// still ends as cleanly. One scope at a time.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  struct sigaction previousInt_ {};
  struct sigaction previousTerm_ {};
  bool ownsInt_ = false, ownsTerm_ = false;
};

// The first SIGINT or SIGTERM received since the latest scope began, or 0.
int interrupted();

// "SIGINT", "SIGTERM", else "signal N".
std::string signalName(int signal);

// 128 + signal: 130 for SIGINT, 143 for SIGTERM.
int interruptExitCode(int signal);

}  // namespace s3d::cli
