// DispatcherNode over real Fast DDS participants on this process's own domain: test workers
// (Services of kind "evaluator" that answer the jobs addressed to them) and a test archive (kind
// "archive", keeps the first result per job id and acknowledges every result), each on its own
// participant as separate processes would be.
#include "dart/dispatch/dispatcher_node.h"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

#include "dart/dds/service.h"
#include "dart/dds/topics.h"
#include "dart/test_support/test_domain.h"

namespace dart::dispatch {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// Answers each job addressed to it after `delay`, `slots` at a time; Hang() stops answering
// (and PauseHeartbeat makes it look dead). A deaf worker reports itself active with free slots
// but never opens its job reader (a worker whose reader has not matched yet, for as long as the
// test likes).
class TestWorker : public dds::Service {
 public:
  TestWorker(std::string id, uint32_t slots, milliseconds delay, bool deaf = false)
      : Service({.id = std::move(id), .kind = "evaluator"}),
        slots_(slots),
        delay_(delay),
        deaf_(deaf) {}
  ~TestWorker() override { Shutdown(); }
  void Hang() { hang_ = true; }
  int answered() const { return answered_; }

 protected:
  void OnConfigure() override {
    results_ = std::make_unique<dds::Publisher<dart::msg::EvalResultPubSubType>>(
        participant_ptr(), dds::topics::kEvalResults, dds::TopicClass::kWork);
    SetSlots(slots_, 0);
  }
  void OnActivate() override {
    if (deaf_) return;
    dds::Subscriber<dart::msg::EvalJobPubSubType>::Callbacks cb;
    cb.on_sample = [this](const dart::msg::EvalJob& job, const dds::fdds::SampleInfo&) {
      if (job.worker_id() != id()) return;
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(job);
    };
    jobs_ = std::make_unique<dds::Subscriber<dart::msg::EvalJobPubSubType>>(
        participant_ptr(), dds::topics::kEvalJobs, dds::TopicClass::kWork, cb);
    running_ = true;
    for (uint32_t i = 0; i < slots_; ++i) threads_.emplace_back([this] { Work(); });
  }
  void OnDeactivate() override {
    running_ = false;
    for (auto& t : threads_) t.join();
    threads_.clear();
    jobs_.reset();
  }
  void OnShutdown() override { results_.reset(); }

 private:
  void Work() {
    while (running_) {
      std::optional<dart::msg::EvalJob> job;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!queue_.empty() && !hang_) {
          job = queue_.front();
          queue_.erase(queue_.begin());
        }
      }
      if (!job) {
        std::this_thread::sleep_for(milliseconds(5));
        continue;
      }
      std::this_thread::sleep_for(delay_);
      if (hang_) continue;
      dart::msg::EvalResult r;
      r.job_id(job->job_id());
      r.worker_id(id());
      r.attempt(job->attempt());
      r.task(job->task());
      r.fitness(0.5);
      ++answered_;
      results_->Write(r);
    }
  }
  uint32_t slots_;
  milliseconds delay_;
  bool deaf_;
  std::atomic<bool> hang_{false}, running_{false};
  std::atomic<int> answered_{0};
  std::mutex mutex_;
  std::vector<dart::msg::EvalJob> queue_;
  std::vector<std::thread> threads_;
  std::unique_ptr<dds::Publisher<dart::msg::EvalResultPubSubType>> results_;
  std::unique_ptr<dds::Subscriber<dart::msg::EvalJobPubSubType>> jobs_;
};

// Keeps the first result per job id (its worker and error) and acknowledges every result.
class TestArchive : public dds::Service {
 public:
  explicit TestArchive(std::string id) : Service({.id = std::move(id), .kind = "archive"}) {}
  ~TestArchive() override { Shutdown(); }
  struct Stored {
    std::string worker, error;
    uint32_t attempt = 0;
  };
  std::map<std::string, Stored> stored() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stored_;
  }
  int results() const { return results_seen_; }

 protected:
  void OnConfigure() override {
    acks_ = std::make_unique<dds::Publisher<dart::msg::EvalAckPubSubType>>(
        participant_ptr(), dds::topics::kEvalAcks, dds::TopicClass::kWork);
    dds::Subscriber<dart::msg::EvalResultPubSubType>::Callbacks cb;
    cb.on_sample = [this](const dart::msg::EvalResult& r, const dds::fdds::SampleInfo&) {
      ++results_seen_;
      dart::msg::EvalAck ack;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        auto [it, inserted] = stored_.emplace(
            r.job_id().to_string(), Stored{r.worker_id().to_string(), r.error(), r.attempt()});
        ack.job_id(r.job_id());
        ack.attempt(it->second.attempt);
        ack.worker_id(it->second.worker);
        ack.archive_id(id());
        ack.inserted(inserted);
      }
      acks_->Write(ack);
    };
    results_ = std::make_unique<dds::Subscriber<dart::msg::EvalResultPubSubType>>(
        participant_ptr(), dds::topics::kEvalResults, dds::TopicClass::kWork, cb);
  }
  void OnShutdown() override {
    results_.reset();
    acks_.reset();
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Stored> stored_;
  std::atomic<int> results_seen_{0};
  std::unique_ptr<dds::Publisher<dart::msg::EvalAckPubSubType>> acks_;
  std::unique_ptr<dds::Subscriber<dart::msg::EvalResultPubSubType>> results_;
};

std::shared_ptr<dds::Participant> Side(const std::string& name) {
  return dds::testing::LoopbackParticipant(name);
}

// Configures `service` on a participant of its own (as its own process would be) and activates it.
void Start(dds::Service& service, const std::string& side) {
  service.Configure(Side(side));
  service.Activate();
}

dart::msg::EvalJob Job(int i) {
  dart::msg::EvalJob job;
  job.job_id("run/g0/i0/e0/c" + std::to_string(i));
  job.task("push");
  job.clip().fps(50);
  job.clip().num_frames(51);  // 1 s
  return job;
}

DispatcherNodeOptions Options(const std::string& owner) {
  DispatcherNodeOptions o;
  o.owner_id = owner;
  return o;
}

template <typename Pred>
bool WaitFor(Pred pred, milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return pred();
}

TEST(DispatcherNode, TwoWorkersEveryJobRetiredOnce) {
  TestArchive archive("archive-t1");
  Start(archive, "archive");
  TestWorker a("eval-a", 2, milliseconds(30)), b("eval-b", 2, milliseconds(30));
  Start(a, "a");
  Start(b, "b");
  DispatcherNode node(Side("dispatcher"), Options("orchestrator-t1"));
  ASSERT_TRUE(node.WaitForWorkers(2, seconds(15)));
  const int n = 40;
  for (int i = 0; i < n; ++i) node.Submit(Job(i));
  ASSERT_TRUE(node.WaitUntilDone(seconds(60))) << node.Counts().retired << " of " << n;
  const auto counts = node.Counts();
  EXPECT_EQ(counts.retired, n);
  EXPECT_EQ(counts.failed, 0);
  EXPECT_EQ(counts.strikes, 0);
  EXPECT_EQ(counts.assignments, n);  // each job went to exactly one worker
  EXPECT_EQ(static_cast<int>(archive.stored().size()), n);
  EXPECT_EQ(archive.results(), n);  // and was answered once
  EXPECT_GT(a.answered(), 0);
  EXPECT_GT(b.answered(), 0);
  EXPECT_EQ(a.answered() + b.answered(), n);
  node.Clear();
  EXPECT_EQ(node.Counts().jobs, 0);
}

// The race of a worker that reports active before the job writer has matched its reader: a job
// assigned then is lost until its deadline. The deaf worker stands for that window held open.
TEST(DispatcherNode, AWorkerGetsJobsOnlyOnceTheJobWriterMatchedItsReader) {
  TestArchive archive("archive-t5");
  Start(archive, "archive");
  TestWorker deaf("eval-deaf", 4, milliseconds(10), /*deaf=*/true);
  TestWorker b("eval-b5", 2, milliseconds(20));
  Start(deaf, "deaf");
  Start(b, "b");
  DispatcherNode node(Side("dispatcher"), Options("orchestrator-t5"));
  ASSERT_TRUE(node.WaitForWorkers(1, seconds(15)));
  // Both heartbeat; only the one whose reader matched is active.
  ASSERT_TRUE(WaitFor(
      [&] {
        int heard = 0;
        for (const WorkerLoad& w : node.Workers()) heard += w.alive;
        return heard == 2;
      },
      seconds(15)));
  for (const WorkerLoad& w : node.Workers()) {
    EXPECT_EQ(w.active, w.id == "eval-b5") << w.id;
  }
  const int n = 10;
  for (int i = 0; i < n; ++i) node.Submit(Job(i));
  ASSERT_TRUE(node.WaitUntilDone(seconds(30))) << node.Counts().retired << " of " << n;
  const auto counts = node.Counts();
  EXPECT_EQ(counts.retired, n);
  EXPECT_EQ(counts.strikes, 0);      // none went to the deaf worker and timed out
  EXPECT_EQ(counts.assignments, n);  // each job was assigned once
  EXPECT_EQ(b.answered(), n);
}

TEST(DispatcherNode, AWorkerThatStopsIsReplacedWithTheNextAttempt) {
  TestArchive archive("archive-t2");
  Start(archive, "archive");
  TestWorker a("eval-a2", 2, milliseconds(200)), b("eval-b2", 1, milliseconds(20));
  Start(a, "a");
  Start(b, "b");
  DispatcherNode node(Side("dispatcher"), Options("orchestrator-t2"));
  ASSERT_TRUE(node.WaitForWorkers(2, seconds(15)));
  const int n = 12;
  for (int i = 0; i < n; ++i) node.Submit(Job(i));
  // As soon as the first results are in, the slow worker hangs and its heartbeat stops.
  ASSERT_TRUE(WaitFor([&] { return archive.stored().size() >= 2; }, seconds(20)));
  a.Hang();
  a.PauseHeartbeat(true);
  ASSERT_TRUE(node.WaitUntilDone(seconds(60))) << node.Counts().retired << " of " << n;
  const auto counts = node.Counts();
  EXPECT_EQ(counts.retired, n);
  EXPECT_EQ(counts.failed, 0);
  EXPECT_GE(counts.strikes, 1);  // a held jobs when it stopped
  const auto stored = archive.stored();
  EXPECT_EQ(static_cast<int>(stored.size()), n);
  int reassigned = 0;
  for (const auto& [job, s] : stored) {
    if (s.attempt > 0) {
      ++reassigned;
      EXPECT_EQ(s.worker, "eval-b2") << job;
    }
  }
  EXPECT_GE(reassigned, 1);
  a.PauseHeartbeat(false);
}

TEST(DispatcherNode, ResultsLostWhileTheArchiveIsDownAreReissued) {
  auto archive = std::make_unique<TestArchive>("archive-t3");
  archive->Configure(Side("archive"));
  archive->Activate();
  TestWorker a("eval-a3", 2, milliseconds(100));
  Start(a, "a");
  DispatcherNode node(Side("dispatcher"), Options("orchestrator-t3"));
  ASSERT_TRUE(node.WaitForWorkers(1, seconds(15)));
  const int n = 10;
  for (int i = 0; i < n; ++i) node.Submit(Job(i));
  ASSERT_TRUE(WaitFor([&] { return archive->stored().size() >= 2; }, seconds(20)));
  const auto before = archive->stored();
  archive.reset();  // shut down: finalized, its readers gone
  ASSERT_TRUE(WaitFor([&] { return !node.ArchiveAlive(); }, seconds(10)));
  std::this_thread::sleep_for(milliseconds(500));  // results published now reach no archive
  EXPECT_FALSE(node.Done());
  auto again = std::make_unique<TestArchive>("archive-t3b");
  again->Configure(Side("archive2"));
  again->Activate();
  ASSERT_TRUE(node.WaitUntilDone(seconds(60))) << node.Counts().retired << " of " << n;
  const auto counts = node.Counts();
  EXPECT_EQ(counts.retired, n);
  EXPECT_EQ(counts.failed, 0);
  EXPECT_EQ(counts.strikes, 0);  // the lost results were no worker's fault
  // Every job not stored by the first archive was stored by the second.
  const auto after = again->stored();
  for (int i = 0; i < n; ++i) {
    const std::string id = Job(i).job_id().to_string();
    EXPECT_TRUE(before.count(id) + after.count(id) >= 1) << id;
  }
}

TEST(DispatcherNode, AJobOutOfAttemptsIsRecordedAsFailedWithItsReason) {
  TestArchive archive("archive-t4");
  Start(archive, "archive");
  TestWorker a("eval-a4", 1, milliseconds(10));
  Start(a, "a");
  a.Hang();  // takes jobs, never answers
  DispatcherNodeOptions options = Options("orchestrator-t4");
  options.dispatch.max_attempts = 2;
  options.dispatch.deadline_base_s = 0.4;
  options.dispatch.deadline_per_clip_s = 0;
  DispatcherNode node(Side("dispatcher"), options);
  ASSERT_TRUE(node.WaitForWorkers(1, seconds(15)));
  node.Submit(Job(0));
  ASSERT_TRUE(node.WaitUntilDone(seconds(30)));
  EXPECT_EQ(node.Counts().failed, 1);
  ASSERT_EQ(node.Failures().size(), 1u);
  EXPECT_EQ(node.Failures()[0].attempts, 2);
  const auto stored = archive.stored();
  const std::string id = Job(0).job_id().to_string();
  ASSERT_EQ(stored.count(id), 1u);
  const auto& record = stored.at(id);
  EXPECT_EQ(record.worker, "orchestrator-t4");
  EXPECT_NE(
      record.error.find("dispatcher: failed after 2 attempts: deadline 0.4 s passed on worker "
                        "eval-a4; deadline 0.4 s passed on worker eval-a4"),
      std::string::npos)
      << record.error;
}

}  // namespace
}  // namespace dart::dispatch
