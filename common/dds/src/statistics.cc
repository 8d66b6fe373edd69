#include "dart/dds/statistics.h"

#include <atomic>
#include <cstdlib>

namespace dart::dds {
namespace {
std::atomic<bool> enabled{false};
}  // namespace

void EnableStatistics() {
  enabled = true;
  setenv("FASTDDS_STATISTICS", kAllStatisticsTopics, 1);
}

bool StatisticsEnabled() { return enabled.load(); }

}  // namespace dart::dds
