// ShutdownSignal: turns SIGINT/SIGTERM into a flag that threads can wait on. The signal handler
// only stores to a lock-free atomic (async-signal-safe); waiters poll it every 50 ms, and
// Request() wakes them at once for programmatic stops.
#pragma once

#include <chrono>

namespace dart::dds {

class ShutdownSignal {
 public:
  // Installs the SIGINT/SIGTERM handlers (once per process) and clears the flag.
  static void Install();
  static void Request();
  static bool Requested();
  // True when shutdown was requested before the timeout passed.
  static bool WaitFor(std::chrono::milliseconds timeout);
  // The signal number that requested shutdown, 0 if none or Request().
  static int Signal();
};

}  // namespace dart::dds
