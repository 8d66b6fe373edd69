// Fast DDS statistics: with --statistics (EnableStatistics) a dart participant publishes the
// `_fastdds_statistics_*` topics that Fast DDS Monitor reads; another participant on the domain
// (loopback, the test's own domain) discovers their writers.
#include "dart/dds/statistics.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <set>
#include <string>

#include "dart/dds/participant.h"
#include "dart/test_support/test_domain.h"

namespace dart::dds {
namespace {

class TopicsSeen : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex_);
    topics_.insert(info.info.topicName().to_string());
    cv_.notify_all();
  }
  // Waits for a writer on a topic that starts with `prefix`; returns how many such topics.
  size_t WaitFor(const std::string& prefix, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return Count(prefix) > 0; });
    return Count(prefix);
  }

 private:
  size_t Count(const std::string& prefix) const {
    size_t n = 0;
    for (const auto& t : topics_) n += t.rfind(prefix, 0) == 0;
    return n;
  }
  std::mutex mutex_;
  std::condition_variable cv_;
  std::set<std::string> topics_;
};

// A loopback participant on the test's domain named `name`, `listener` (if any) on it.
std::shared_ptr<Participant> Join(const std::string& name, TopicsSeen* listener = nullptr) {
  return Participant::Create({.domain_id = testing::TestDomain(),
                              .profile = "loopback",
                              .name = name,
                              .listener = listener});
}

TEST(Statistics, EnabledParticipantsPublishTheStatisticsTopics) {
  {
    // Off by default: a plain participant publishes none.
    TopicsSeen seen;
    auto watcher = Join("statistics watcher", &seen);
    auto plain = Join("plain");
    EXPECT_EQ(seen.WaitFor("_fastdds_statistics_", std::chrono::milliseconds(2000)), 0u);
  }
  // Enabled as the commands enable it: before any participant exists (setenv is not safe while
  // other threads may read the environment).
  EXPECT_FALSE(StatisticsEnabled());
  EnableStatistics();
  EXPECT_TRUE(StatisticsEnabled());
  EXPECT_STREQ(std::getenv("FASTDDS_STATISTICS"), kAllStatisticsTopics);
  TopicsSeen seen;
  auto watcher = Join("statistics watcher", &seen);
  auto with = Join("with statistics");
  const size_t n = seen.WaitFor("_fastdds_statistics_", std::chrono::milliseconds(10000));
  std::printf("statistics topics discovered: %zu\n", n);
  EXPECT_GE(n, 1u);
}

}  // namespace
}  // namespace dart::dds
