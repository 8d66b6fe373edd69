#include "dart/deploy/realtime.h"

#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>

#include <cmath>
#include <cstring>

#include "dart/core/error.h"

namespace dart::deploy {
namespace {

constexpr int64_t kNs = 1'000'000'000;

int64_t ToNs(const timespec& t) { return static_cast<int64_t>(t.tv_sec) * kNs + t.tv_nsec; }
timespec FromNs(int64_t ns) {
  timespec t{};
  t.tv_sec = static_cast<time_t>(ns / kNs);
  t.tv_nsec = static_cast<long>(ns % kNs);
  return t;
}

void Warn(RealtimeReport& report, const std::string& what) {
  spdlog::warn("realtime: {}", what);
  report.warnings += (report.warnings.empty() ? "" : "; ") + what;
}

}  // namespace

double MonotonicSeconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

RealtimeReport PrepareRealtime(const LoopConfig& loop) {
  RealtimeReport report;
  if (loop.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      report.memory_locked = true;
    } else {
      Warn(report, fmt::format("mlockall failed ({}): memory may be paged out; raise "
                               "RLIMIT_MEMLOCK (ulimit -l) or run with CAP_IPC_LOCK",
                               std::strerror(errno)));
    }
  }
  if (loop.fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = loop.fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (rc == 0) {
      report.fifo = true;
    } else {
      Warn(report, fmt::format("SCHED_FIFO priority {} refused ({}): the normal scheduler runs "
                               "the loop; needs CAP_SYS_NICE or an rtprio limit",
                               loop.fifo_priority, std::strerror(rc)));
    }
  }
  if (loop.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<size_t>(loop.cpu), &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc == 0) {
      report.pinned = true;
    } else {
      Warn(report,
           fmt::format("could not pin the loop to CPU {} ({})", loop.cpu, std::strerror(rc)));
    }
  }
  return report;
}

PeriodicClock::PeriodicClock(double rate_hz)
    : period_ns_(static_cast<int64_t>(std::llround(1e9 / rate_hz))) {
  if (!(rate_hz > 0)) Fail("loop rate {} Hz: expected > 0", rate_hz);
}

void PeriodicClock::Start() { clock_gettime(CLOCK_MONOTONIC, &next_); }

void PeriodicClock::Wait() {
  int64_t next = ToNs(next_) + period_ns_;
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  if (ToNs(now) - next > period_ns_) {
    const int64_t missed = (ToNs(now) - next) / period_ns_;
    overruns_ += missed;
    next += missed * period_ns_;
  }
  next_ = FromNs(next);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr) == EINTR) {
  }
  clock_gettime(CLOCK_MONOTONIC, &now);
  last_latency_ns_ = std::max<int64_t>(0, ToNs(now) - next);
}

}  // namespace dart::deploy
