// The orchestrator's steady-clock helper, shared by its two source files.
#pragma once

#include <chrono>

namespace dart::orchestrator::detail {

using SteadyClock = std::chrono::steady_clock;

// Seconds since `t`.
inline double Since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

}  // namespace dart::orchestrator::detail
