// The dispatcher's rules, step by step on a clock of our own.
#include "dart/dispatch/dispatcher.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <initializer_list>
#include <random>
#include <set>
#include <utility>

#include "dart/core/error.h"
#include "dart/test_support/expect_error.h"

namespace dart::dispatch {
namespace {

// "j3", "w1": an id (built with fmt, not operator+: GCC 12 warns falsely on "j" + to_string).
std::string Id(const char* prefix, int i) { return fmt::format("{}{}", prefix, i); }

using std::chrono::milliseconds;
using std::chrono::seconds;

class DispatcherTest : public ::testing::Test {
 protected:
  DispatcherTest() : d_(Options()) {}
  static DispatcherOptions Options() {
    DispatcherOptions o;
    o.max_attempts = 3;
    o.deadline_base_s = 10;
    o.deadline_per_clip_s = 2;
    o.ack_timeout_s = 5;
    o.worker_lease_s = 3;
    return o;
  }
  void Worker(const std::string& id, uint32_t free, uint32_t busy = 0, bool active = true) {
    d_.OnWorkerStatus({.id = id, .active = active, .free_slots = free, .busy_slots = busy}, now_);
  }
  // Workers with their free slots, active, and the archive live.
  void Live(std::initializer_list<std::pair<const char*, uint32_t>> workers) {
    for (const auto& [id, free] : workers) Worker(id, free);
    d_.OnArchiveStatus("archive", true, now_);
  }
  void Heartbeat() {  // every worker and the archive report again
    for (const auto& w : d_.Workers(now_)) {
      if (w.alive) Worker(w.id, static_cast<uint32_t>(w.capacity));
    }
    d_.OnArchiveStatus("archive", true, now_);
  }
  void Advance(double s) {
    now_ += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }
  void AddJobs(int n, double clip_s = 1.0) {
    for (int i = 0; i < n; ++i) d_.AddJob(Id("j", next_++), clip_s);
  }
  std::map<std::string, int> PerWorker(const std::vector<Assignment>& a) {
    std::map<std::string, int> out;
    for (const auto& x : a) ++out[x.worker];
    return out;
  }

  Dispatcher d_;
  TimePoint now_ = Clock::now();
  int next_ = 0;
};

TEST_F(DispatcherTest, AssignsFifoUpToEachWorkersSlots) {
  AddJobs(5);
  Live({{"a", 2}, {"b", 1}});
  const auto step = d_.Poll(now_);
  ASSERT_EQ(step.assignments.size(), 3u);
  EXPECT_EQ(step.assignments[0].job_id, "j0");
  EXPECT_EQ(step.assignments[1].job_id, "j1");
  EXPECT_EQ(step.assignments[2].job_id, "j2");
  EXPECT_EQ(PerWorker(step.assignments), (std::map<std::string, int>{{"a", 2}, {"b", 1}}));
  for (const auto& a : step.assignments) EXPECT_EQ(a.attempt, 0);
  EXPECT_EQ(d_.State("j3"), JobState::kQueued);
  EXPECT_TRUE(d_.Poll(now_).assignments.empty());  // every slot taken
  const auto counts = d_.Counts();
  EXPECT_EQ(counts.assigned, 3);
  EXPECT_EQ(counts.queued, 2);
}

TEST_F(DispatcherTest, NothingIsAssignedWithoutALiveArchive) {
  AddJobs(2);
  Worker("a", 2);
  EXPECT_TRUE(d_.Poll(now_).assignments.empty());
  d_.OnArchiveStatus("archive", false, now_);  // inactive
  EXPECT_TRUE(d_.Poll(now_).assignments.empty());
  d_.OnArchiveStatus("archive", true, now_);
  EXPECT_EQ(d_.Poll(now_).assignments.size(), 2u);
}

TEST_F(DispatcherTest, InactiveWorkersAndUnknownCapacityGetNothing) {
  AddJobs(2);
  d_.OnArchiveStatus("archive", true, now_);
  Worker("a", 2, 0, /*active=*/false);
  Worker("b", 0, 0);
  EXPECT_TRUE(d_.Poll(now_).assignments.empty());
}

TEST_F(DispatcherTest, ResultFreesTheSlotAndTheAckRetires) {
  AddJobs(3);
  Live({{"a", 1}});
  ASSERT_EQ(d_.Poll(now_).assignments.size(), 1u);
  d_.OnResult("j0", "a", 0, now_);
  EXPECT_EQ(d_.State("j0"), JobState::kAwaitingAck);
  const auto step = d_.Poll(now_);
  ASSERT_EQ(step.assignments.size(), 1u);  // the slot is free again
  EXPECT_EQ(step.assignments[0].job_id, "j1");
  EXPECT_EQ(d_.OnAck("j0", false, now_), JobState::kRetired);
  EXPECT_EQ(d_.OnAck("j0", false, now_), JobState::kRetired);  // a duplicate ack changes nothing
  EXPECT_FALSE(d_.Done());
  // An ack may arrive before the result is seen: it retires the job all the same.
  EXPECT_EQ(d_.OnAck("j1", false, now_), JobState::kRetired);
  ASSERT_EQ(d_.Poll(now_).assignments.size(), 1u);
  d_.OnResult("j2", "a", 0, now_);
  d_.OnAck("j2", false, now_);
  EXPECT_TRUE(d_.Done());
  EXPECT_EQ(d_.Counts().retired, 3);
  EXPECT_EQ(d_.Counts().assignments, 3);
  EXPECT_EQ(d_.Workers(now_)[0].results, 2);
  d_.Clear();
  EXPECT_EQ(d_.Counts().jobs, 0);
  EXPECT_EQ(d_.OnAck("j9", false, now_), JobState::kQueued);  // unknown: ignored
}

TEST_F(DispatcherTest, LostWorkersJobsGoToAnotherWithTheNextAttempt) {
  AddJobs(2);
  Live({{"a", 2}, {"b", 1}});
  const auto first = d_.Poll(now_);
  EXPECT_EQ(PerWorker(first.assignments), (std::map<std::string, int>{{"a", 2}}));
  d_.OnWorkerLost("a", "lost liveliness", now_);
  EXPECT_EQ(d_.State("j0"), JobState::kQueued);
  const auto second = d_.Poll(now_);
  ASSERT_EQ(second.assignments.size(), 1u);  // b has one slot
  EXPECT_EQ(second.assignments[0].worker, "b");
  EXPECT_EQ(second.assignments[0].job_id, "j0");
  EXPECT_EQ(second.assignments[0].attempt, 1);
  EXPECT_EQ(d_.Counts().strikes, 2);
  EXPECT_FALSE(d_.Workers(now_)[0].alive);
  // The worker comes back: it gets jobs again.
  Worker("a", 2);
  const auto third = d_.Poll(now_);
  ASSERT_EQ(third.assignments.size(), 1u);
  EXPECT_EQ(third.assignments[0].job_id, "j1");
  EXPECT_EQ(third.assignments[0].attempt, 1);
}

TEST_F(DispatcherTest, AWorkerNotHeardForTheLeaseIsLost) {
  AddJobs(1);
  Live({{"a", 1}, {"b", 1}});
  const auto first = d_.Poll(now_);
  ASSERT_EQ(first.assignments.size(), 1u);
  const std::string assignee = first.assignments[0].worker;
  const std::string other = assignee == "a" ? "b" : "a";
  for (int i = 0; i < 10; ++i) {  // 2.5 s: within the 3 s lease the assignee is kept
    Advance(0.25);
    Worker(other, 1);
    d_.OnArchiveStatus("archive", true, now_);
    EXPECT_TRUE(d_.Poll(now_).assignments.empty());
  }
  Advance(0.75);  // 3.25 s since the assignee was heard
  Worker(other, 1);
  d_.OnArchiveStatus("archive", true, now_);
  const auto step = d_.Poll(now_);
  ASSERT_EQ(step.assignments.size(), 1u);
  EXPECT_EQ(step.assignments[0].worker, other);
  EXPECT_EQ(step.assignments[0].attempt, 1);
}

TEST_F(DispatcherTest, FinalizedWorkerIsLostAtOnce) {
  AddJobs(1);
  Live({{"a", 1}});
  ASSERT_EQ(d_.Poll(now_).assignments.size(), 1u);
  d_.OnWorkerStatus({.id = "a", .finalized = true}, now_);
  EXPECT_EQ(d_.State("j0"), JobState::kQueued);
  EXPECT_TRUE(d_.Poll(now_).assignments.empty());
}

TEST_F(DispatcherTest, DeadlineGrowsWithTheClipAndReassigns) {
  AddJobs(1, /*clip_s=*/5.0);  // deadline 10 + 2 x 5 = 20 s
  Live({{"a", 1}, {"b", 1}});
  const std::string first = d_.Poll(now_).assignments.at(0).worker;
  Advance(19.5);
  Heartbeat();
  EXPECT_TRUE(d_.Poll(now_).assignments.empty());
  EXPECT_EQ(d_.State("j0"), JobState::kAssigned);
  Advance(1.0);
  Heartbeat();
  const auto step = d_.Poll(now_);
  ASSERT_EQ(step.assignments.size(), 1u);
  EXPECT_EQ(step.assignments[0].attempt, 1);
  // The first worker is free again in the dispatcher's books, so either may get it.
  EXPECT_EQ(d_.Counts().strikes, 1);
  (void)first;
}

TEST_F(DispatcherTest, FailsAfterMaxAttemptsWithEveryReasonAndWaitsForTheRecordsAck) {
  AddJobs(1);
  d_.OnArchiveStatus("archive", true, now_);
  for (int i = 0; i < 3; ++i) {
    Worker(Id("w", i), 1);
    const auto step = d_.Poll(now_);
    ASSERT_EQ(step.assignments.size(), 1u) << i;
    EXPECT_EQ(step.assignments[0].attempt, i);
    d_.OnWorkerLost(Id("w", i), "lost liveliness", now_);
  }
  EXPECT_EQ(d_.State("j0"), JobState::kFailing);
  Worker("w9", 1);
  auto step = d_.Poll(now_);
  EXPECT_TRUE(step.assignments.empty());  // a failing job is never assigned again
  ASSERT_EQ(step.failures.size(), 1u);
  EXPECT_EQ(step.failures[0].attempts, 3);
  EXPECT_EQ(step.failures[0].reason,
            "worker w0 lost liveliness; worker w1 lost liveliness; worker w2 lost liveliness");
  EXPECT_TRUE(d_.Poll(now_).failures.empty());  // sent once ...
  Advance(5.5);
  Heartbeat();
  EXPECT_EQ(d_.Poll(now_).failures.size(), 1u);  // ... and again when not acknowledged in time
  EXPECT_FALSE(d_.Done());
  EXPECT_EQ(d_.OnAck("j0", /*failure_record=*/true, now_), JobState::kFailed);
  EXPECT_TRUE(d_.Done());
  ASSERT_EQ(d_.failed().size(), 1u);
  EXPECT_EQ(d_.failed()[0].job_id, "j0");
  EXPECT_EQ(d_.Counts().failed, 1);
}

TEST_F(DispatcherTest, AFailingJobWhoseLateResultWasStoredIsRetired) {
  DispatcherOptions o = Options();
  o.max_attempts = 1;
  Dispatcher d(o);
  d.AddJob("j", 1);
  d.OnArchiveStatus("archive", true, now_);
  d.OnWorkerStatus({.id = "a", .active = true, .free_slots = 1}, now_);
  ASSERT_EQ(d.Poll(now_).assignments.size(), 1u);
  d.OnWorkerLost("a", "lost liveliness", now_);
  EXPECT_EQ(d.State("j"), JobState::kFailing);
  // The worker's result reached the archive before the failure record did.
  EXPECT_EQ(d.OnAck("j", /*failure_record=*/false, now_), JobState::kRetired);
  EXPECT_TRUE(d.failed().empty());
}

TEST_F(DispatcherTest, ResultsLostWithTheArchiveAreReissuedWithoutAStrike) {
  AddJobs(2);
  Live({{"a", 2}});
  ASSERT_EQ(d_.Poll(now_).assignments.size(), 2u);
  d_.OnResult("j0", "a", 0, now_);
  d_.OnArchiveLost("archive", now_);
  EXPECT_FALSE(d_.ArchiveAlive(now_));
  auto step = d_.Poll(now_);
  EXPECT_TRUE(step.assignments.empty());  // nothing is assigned while no archive is alive
  EXPECT_EQ(d_.State("j0"), JobState::kQueued);
  d_.OnResult("j1", "a", 0, now_);  // published while the archive is down: lost
  d_.Poll(now_);
  EXPECT_EQ(d_.State("j1"), JobState::kQueued);
  Advance(1);
  Heartbeat();  // the archive is back
  step = d_.Poll(now_);
  ASSERT_EQ(step.assignments.size(), 2u);
  EXPECT_EQ(step.assignments[0].attempt, 1);
  EXPECT_EQ(step.assignments[1].attempt, 1);
  EXPECT_EQ(d_.Counts().strikes, 0);
  EXPECT_EQ(d_.Counts().archive_reissues, 2);
}

TEST_F(DispatcherTest, AnArchiveNotHeardForTheLeaseCountsAsDown) {
  AddJobs(1);
  Live({{"a", 1}});
  EXPECT_TRUE(d_.ArchiveAlive(now_));
  Advance(3.5);
  Worker("a", 1);
  EXPECT_FALSE(d_.ArchiveAlive(now_));
  EXPECT_TRUE(d_.Poll(now_).assignments.empty());
}

TEST_F(DispatcherTest, MissingAckIsAStrike) {
  AddJobs(1);
  Live({{"a", 1}});
  ASSERT_EQ(d_.Poll(now_).assignments.size(), 1u);
  d_.OnResult("j0", "a", 0, now_);
  Advance(5.5);
  Heartbeat();
  const auto step = d_.Poll(now_);
  ASSERT_EQ(step.assignments.size(), 1u);
  EXPECT_EQ(step.assignments[0].attempt, 1);
  EXPECT_EQ(d_.Counts().strikes, 1);
}

TEST_F(DispatcherTest, ALateResultFromAStaleAttemptCounts) {
  AddJobs(1);
  Live({{"a", 1}, {"b", 1}});
  const std::string first = d_.Poll(now_).assignments.at(0).worker;
  d_.OnWorkerLost(first, "lost liveliness", now_);
  const auto second = d_.Poll(now_).assignments.at(0);
  EXPECT_NE(second.worker, first);
  d_.OnResult("j0", first, 0, now_);  // the "lost" worker answers after all
  EXPECT_EQ(d_.State("j0"), JobState::kAwaitingAck);
  EXPECT_EQ(d_.OnAck("j0", false, now_), JobState::kRetired);
  d_.OnResult("j0", second.worker, 1, now_);  // the second answer changes nothing
  EXPECT_EQ(d_.State("j0"), JobState::kRetired);
  EXPECT_TRUE(d_.Done());
}

TEST_F(DispatcherTest, AJobThatCannotRunIsFailedThroughItsRecord) {
  d_.OnArchiveStatus("archive", true, now_);
  Worker("a", 1);
  d_.AddFailing("missing", "generator: no candidate");
  EXPECT_EQ(d_.State("missing"), JobState::kFailing);
  const auto step = d_.Poll(now_);
  EXPECT_TRUE(step.assignments.empty());
  ASSERT_EQ(step.failures.size(), 1u);
  EXPECT_EQ(step.failures[0].reason, "generator: no candidate");
  EXPECT_EQ(step.failures[0].attempts, 0);
  EXPECT_EQ(d_.OnAck("missing", true, now_), JobState::kFailed);
  EXPECT_TRUE(d_.Done());
}

TEST_F(DispatcherTest, WorkersReportTheAgeOfTheirOldestJob) {
  AddJobs(2);
  Live({{"a", 2}});
  ASSERT_EQ(d_.Poll(now_).assignments.size(), 2u);
  Advance(1.5);
  Worker("a", 2);
  const auto w = d_.Workers(now_);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].in_flight, 2);
  EXPECT_NEAR(w[0].oldest_s, 1.5, 1e-6);
  EXPECT_NEAR(w[0].age_s, 0.0, 1e-6);
}

TEST_F(DispatcherTest, PausedAssignsNothingNew) {
  AddJobs(2);
  Live({{"a", 2}});
  d_.SetPaused(true);
  EXPECT_TRUE(d_.Poll(now_).assignments.empty());
  d_.SetPaused(false);
  EXPECT_EQ(d_.Poll(now_).assignments.size(), 2u);
}

TEST_F(DispatcherTest, RejectsDuplicateIdsAndClearingOpenWork) {
  AddJobs(1);
  test_support::ExpectError([&] { d_.AddJob("j0", 1); }, {"job 'j0' was already added"});
  test_support::ExpectError([&] { d_.Clear(); }, {"jobs still open"});
  test_support::ExpectError([&] { d_.State("nope"); }, {"unknown job 'nope'"});
}

TEST(DispatcherOptions, ReadsAndChecksItsKeys) {
  Config cfg = Config::Parse("max_attempts: 5\nack_timeout_s: 12\n", "test");
  const DispatcherOptions o = DispatcherOptions::FromConfig(cfg);
  EXPECT_EQ(o.max_attempts, 5);
  EXPECT_EQ(o.ack_timeout_s, 12);
  EXPECT_EQ(o.deadline_base_s, 60);
  EXPECT_DOUBLE_EQ(o.Deadline(3), 90);
  test_support::ExpectError(
      [] { DispatcherOptions::FromConfig(Config::Parse("max_attempts: 0\n", "test")); },
      {"max_attempts"});
  test_support::ExpectError(
      [] { DispatcherOptions::FromConfig(Config::Parse("worker_lease_s: -1\n", "test")); },
      {"worker_lease_s"});
}

// Random events on 60 jobs and 4 workers (losses, comebacks, late and duplicate results and
// acks, the archive going down): at every step no job is with two workers, no worker holds more
// than its slots, and in the end every job is retired or failed exactly once.
TEST_F(DispatcherTest, RandomFaultsKeepTheInvariants) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    DispatcherOptions o = Options();
    o.max_attempts = 4;
    Dispatcher d(o);
    std::mt19937_64 rng(seed);
    TimePoint now = Clock::now();
    const int jobs = 60;
    for (int i = 0; i < jobs; ++i) d.AddJob(Id("j", i), 1.0);
    const std::vector<std::string> workers = {"w0", "w1", "w2", "w3"};
    std::map<std::string, bool> up = {{"w0", true}, {"w1", true}, {"w2", true}, {"w3", true}};
    bool archive_up = true;
    std::map<std::string, std::pair<std::string, int>> running;  // job -> worker, attempt
    std::set<std::string> stored;                                // the archive's job ids
    std::map<std::string, int> endings;
    int steps = 0;
    auto ack = [&](const std::string& job, bool record) {
      const JobState before = d.State(job);
      const JobState after = d.OnAck(job, record, now);
      if (before != after && (after == JobState::kRetired || after == JobState::kFailed)) {
        ++endings[job];
      }
    };
    while (!d.Done() && steps < 20000) {
      ++steps;
      now += milliseconds(100);
      for (const auto& w : workers) {
        if (up[w]) d.OnWorkerStatus({.id = w, .active = true, .free_slots = 2}, now);
      }
      if (archive_up) d.OnArchiveStatus("archive", true, now);
      const auto step = d.Poll(now);
      for (const auto& a : step.assignments) {
        EXPECT_TRUE(up[a.worker]);
        running[a.job_id] = {a.worker, a.attempt};
      }
      for (const auto& f : step.failures) {
        if (archive_up && rng() % 4 != 0) {  // the record may be lost
          stored.insert(f.job_id);
          ack(f.job_id, true);
        }
      }
      // Invariants.
      std::map<std::string, int> held;
      for (const auto& w : d.Workers(now)) {
        EXPECT_LE(w.in_flight, w.capacity) << w.id;
        held[w.id] = w.in_flight;
      }
      const auto c = d.Counts();
      int64_t in_flight = 0;
      for (const auto& [w, n] : held) in_flight += n;
      EXPECT_EQ(in_flight, c.assigned);
      // Workers answer some of their jobs; a result may be stored and acknowledged, or lost.
      for (auto it = running.begin(); it != running.end();) {
        const auto [worker, attempt] = it->second;
        if (rng() % 3 != 0) {
          ++it;
          continue;
        }
        const std::string job = it->first;
        if (up[worker] || rng() % 5 == 0) {  // a lost worker sometimes answers late
          d.OnResult(job, worker, attempt, now);
          if (archive_up && rng() % 10 != 0) {
            stored.insert(job);
            ack(job, false);
          }
        }
        it = running.erase(it);
      }
      // Faults.
      const auto r = rng() % 100;
      if (r < 3) {
        const std::string w = workers[rng() % workers.size()];
        if (up[w]) {
          up[w] = false;
          d.OnWorkerLost(w, "killed", now);
        }
      } else if (r < 8) {
        for (auto& [w, u] : up) u = true;
      } else if (r < 10) {
        archive_up = !archive_up;
        if (!archive_up) d.OnArchiveLost("archive", now);
      }
    }
    ASSERT_TRUE(d.Done()) << "seed " << seed << " after " << steps << " steps";
    const auto c = d.Counts();
    EXPECT_EQ(c.retired + c.failed, jobs) << seed;
    EXPECT_EQ(static_cast<int>(endings.size()), jobs) << seed;
    for (const auto& [job, n] : endings) EXPECT_EQ(n, 1) << job;
    for (const auto& [job, n] : endings) EXPECT_TRUE(stored.count(job) == 1) << job;
  }
}

}  // namespace
}  // namespace dart::dispatch
