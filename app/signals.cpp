#include "app/signals.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace fictio::app {

namespace {
std::atomic<int> requested{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler needs a lock-free flag");

extern "C" void on_stop_signal(int sig) {
  int none = 0;
  if (!requested.compare_exchange_strong(none, sig)) _exit(128 + sig);  // the second: at once
  static const char text[] =
      "\nfictio: stop requested: finishing the step, then writing the final snapshot and "
      "summary.json, and for a coupled run a checkpoint to continue from (a second signal "
      "exits at once)\n";
  (void)!write(STDERR_FILENO, text, sizeof text - 1);
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int stop_signal() { return requested.load(std::memory_order_relaxed); }

const char* stop_signal_name() {
  switch (stop_signal()) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return stop_signal() ? "signal" : "";
  }
}

int stop_exit_status() { return 128 + stop_signal(); }

}  // namespace fictio::app
