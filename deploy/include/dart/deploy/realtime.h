// Real-time-friendly loop helpers: memory locking (mlockall, a warning where not permitted),
// optional SCHED_FIFO and CPU affinity for the calling thread, and a periodic clock that sleeps
// with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) on an absolute schedule, so the period
// does not drift with the work done in each cycle.
#pragma once

#include <cstdint>
#include <ctime>
#include <string>

#include "dart/deploy/deploy_config.h"

namespace dart::deploy {

// Seconds on CLOCK_MONOTONIC.
double MonotonicSeconds();

struct RealtimeReport {
  bool memory_locked = false;
  bool fifo = false;
  bool pinned = false;
  std::string warnings;  // what could not be done and why ("" when all was)
};

// Applies `loop` to the calling thread (and mlockall to the process); logs each warning.
RealtimeReport PrepareRealtime(const LoopConfig& loop);

class PeriodicClock {
 public:
  explicit PeriodicClock(double rate_hz);
  // Sets the schedule's origin to now; the first Wait() returns one period later.
  void Start();
  // Sleeps until the next period. A cycle that finds its deadline already past by more than a
  // period skips the missed deadlines (counted in overruns()) instead of bursting to catch up.
  void Wait();
  // How late the last wake-up was, in nanoseconds (>= 0).
  int64_t last_latency_ns() const { return last_latency_ns_; }
  int64_t period_ns() const { return period_ns_; }
  int64_t overruns() const { return overruns_; }

 private:
  int64_t period_ns_;
  timespec next_{};
  int64_t last_latency_ns_ = 0;
  int64_t overruns_ = 0;
};

}  // namespace dart::deploy
