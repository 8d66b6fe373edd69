// A writer process killed (SIGKILL) in the middle of a batch loses nothing it had acknowledged,
// keeps batches whole, and leaves a file that opens and passes PRAGMA integrity_check.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "archive_test_util.h"
#include "dart/archive/archive.h"
#include "dart/test_support/temp_dir.h"

extern char** environ;

namespace dart::archive {
namespace {

constexpr int kBatchSize = 8;

struct Round {
  int acked = -1;  // last batch acknowledged
  int begun = -1;  // last batch begun
};

// Starts the writer at `first`, kills it `delay_us` after it begins batch `kill_at`.
Round KillWriterMidBatch(const std::string& file, int first, int kill_at, int delay_us) {
  int out[2];
  EXPECT_EQ(pipe(out), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  const std::string first_s = std::to_string(first), size_s = std::to_string(kBatchSize);
  const char* argv[] = {ARCHIVE_KILL_WRITER, file.c_str(), first_s.c_str(), "1000",
                        size_s.c_str(),      nullptr};
  pid_t pid = 0;
  EXPECT_EQ(
      posix_spawn(&pid, ARCHIVE_KILL_WRITER, &actions, nullptr, const_cast<char**>(argv), environ),
      0);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  FILE* in = fdopen(out[0], "r");
  Round r;
  char line[64];
  while (std::fgets(line, sizeof line, in)) {
    int b = 0;
    if (std::sscanf(line, "ack %d", &b) == 1) r.acked = b;
    if (std::sscanf(line, "begin %d", &b) == 1) {
      r.begun = b;
      if (b == kill_at) {
        std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
        kill(pid, SIGKILL);
        break;
      }
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  // Acks that raced the kill are read too: they were printed after a commit.
  while (std::fgets(line, sizeof line, in)) {
    int b = 0;
    if (std::sscanf(line, "ack %d", &b) == 1) r.acked = b;
  }
  std::fclose(in);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the writer was not killed";
  return r;
}

TEST(ArchiveKill, SigkillMidBatchLosesNothingAcknowledged) {
  const std::string file = (test_support::MakeTempDir("archive_kill") / "archive.sqlite").string();
  std::mt19937 rng(17);
  int next = 0;
  int64_t expected_min = 0;
  int lost_unacknowledged = 0;  // rounds whose killed batch was cut (killed inside the transaction)
  for (int round = 0; round < 6; ++round) {
    const int kill_at = next + 2 + static_cast<int>(rng() % 3);
    const int delay_us = static_cast<int>(rng() % 4000);
    const Round r = KillWriterMidBatch(file, next, kill_at, delay_us);
    ASSERT_GE(r.acked, next) << "round " << round << ": no batch acknowledged";
    Archive a = Archive::Open(file);
    ASSERT_EQ(a.IntegrityCheck(), "ok") << "round " << round;
    const auto results = a.Results();
    const auto n = static_cast<int64_t>(results.size());
    // Every acknowledged batch is there, whole; the killed one is all there or not at all.
    expected_min += static_cast<int64_t>(r.acked - next + 1) * kBatchSize;
    EXPECT_EQ(n % kBatchSize, 0) << "a batch was cut: " << n << " results";
    EXPECT_GE(n, expected_min) << "round " << round << ": acknowledged rows lost";
    EXPECT_LE(n, expected_min + kBatchSize);
    lost_unacknowledged += r.begun > r.acked && n == expected_min;
    std::set<std::string> ids;
    for (const auto& res : results) ids.insert(res.job_id);
    for (int b = 0; b <= r.acked; ++b) {
      for (int i = 0; i < kBatchSize; ++i) {
        ASSERT_TRUE(ids.count(testing::JobId(b, i)));
      }
    }
    // Every stored elite decodes.
    const auto elites = a.Elites();
    EXPECT_EQ(static_cast<int64_t>(elites.size()), n);
    EXPECT_EQ(a.LoadClips(elites.back().id).rollout.frames(), 300);
    expected_min = n;
    next = static_cast<int>(n / kBatchSize);  // the writer goes on after what is stored
  }
  std::printf("rounds killed inside a transaction: %d of 6\n", lost_unacknowledged);
  // A batch of 8 elites takes longer to write than the kill delays (0-4 ms): measured 6 of 6
  // kills landed inside the transaction, so the mid-batch case is what this test exercises.
  EXPECT_GE(lost_unacknowledged, 1);
}

}  // namespace
}  // namespace dart::archive
