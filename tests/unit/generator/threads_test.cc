// The batch shards of the generator's CPU threads (dart/generator/cpu_shards.h): contiguous,
// near-equal ranges; every shard run once, the others off the calling thread; an error of any
// shard rethrown after all have finished.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "dart/generator/cpu_shards.h"

namespace dart::generator {
namespace {

TEST(CpuShards, CutsTheItemsIntoContiguousNearEqualRanges) {
  const CpuShards three(3, 10);
  ASSERT_EQ(three.count(), 3);
  EXPECT_EQ(three.begin(0), 0);
  EXPECT_EQ(three.begin(1), 3);
  EXPECT_EQ(three.begin(2), 6);
  EXPECT_EQ(three.begin(3), 10);
  EXPECT_EQ(three.size(0) + three.size(1) + three.size(2), 10);
  EXPECT_EQ(three.size(2), 4);
  EXPECT_EQ(CpuShards(8, 2).count(), 2);  // no more shards than items
  EXPECT_EQ(CpuShards(4, 0).count(), 1);  // an empty batch: one empty shard
  EXPECT_EQ(CpuShards(4, 0).size(0), 0);
  EXPECT_EQ(CpuShards(1, 64).count(), 1);
  EXPECT_EQ(ResolveThreads(3), 3);
  // 0: OMP_NUM_THREADS when set, else the cores.
  const char* before = std::getenv("OMP_NUM_THREADS");
  const std::string saved = before != nullptr ? before : "";
  setenv("OMP_NUM_THREADS", "3", 1);
  EXPECT_EQ(ResolveThreads(0), 3);
  setenv("OMP_NUM_THREADS", "none", 1);
  EXPECT_EQ(ResolveThreads(0), std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  unsetenv("OMP_NUM_THREADS");
  EXPECT_EQ(ResolveThreads(0), std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  if (before != nullptr) setenv("OMP_NUM_THREADS", saved.c_str(), 1);
}

TEST(CpuShards, RunsEveryShardOnceAndRethrowsTheFirstError) {
  const CpuShards shards(4, 16);
  std::mutex mutex;
  std::multiset<int> seen;
  std::set<std::thread::id> threads;
  shards.Run([&](int s) {
    const std::lock_guard<std::mutex> lock(mutex);
    seen.insert(s);
    threads.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(seen, (std::multiset<int>{0, 1, 2, 3}));
  EXPECT_EQ(threads.size(), 4u);
  EXPECT_EQ(threads.count(std::this_thread::get_id()), 1u);  // shard 0 on the caller

  std::atomic<int> finished{0};
  try {
    shards.Run([&](int s) {
      ++finished;
      if (s >= 2) throw std::runtime_error("shard " + std::to_string(s));
    });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "shard 2");
  }
  EXPECT_EQ(finished.load(), 4);
}

}  // namespace
}  // namespace dart::generator
