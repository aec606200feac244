#include "cli/pipeline/interrupt.h"

#include <atomic>
#include <cassert>

namespace s3d::cli {
namespace {

// Lock-free, so that the handler may touch it (C++17 [support.signal]).
std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free);
std::atomic<bool> scopeActive{false};

// Async-signal-safe: one compare-exchange on a lock-free atomic, errno untouched.
void onSignal(int signal) {
  int none = 0;
  received.compare_exchange_strong(none, signal);
}

// Installs onSignal for `signal` unless the caller ignores it; true when installed.
bool install(int signal, struct sigaction& previous) {
  sigaction(signal, nullptr, &previous);
  if (previous.sa_handler == SIG_IGN) return false;
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(signal, &action, nullptr);
  return true;
}

}  // namespace

InterruptScope::InterruptScope() {
  [[maybe_unused]] const bool wasActive = scopeActive.exchange(true);
  assert(!wasActive && "one InterruptScope at a time");
  received.store(0);
  ownsInt_ = install(SIGINT, previousInt_);
  ownsTerm_ = install(SIGTERM, previousTerm_);
}

InterruptScope::~InterruptScope() {
  if (ownsTerm_) sigaction(SIGTERM, &previousTerm_, nullptr);
  if (ownsInt_) sigaction(SIGINT, &previousInt_, nullptr);
  scopeActive.store(false);
}

int interrupted() { return received.load(std::memory_order_relaxed); }

std::string signalName(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

int interruptExitCode(int signal) { return 128 + signal; }

}  // namespace s3d::cli
