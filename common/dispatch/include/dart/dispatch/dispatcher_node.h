// DispatcherNode: the Dispatcher (dispatcher.h) on the topics of docs/topics.md. It reads
// dart/status (evaluators' slots and liveliness, the archive's liveliness), dart/eval/results
// (a result frees its worker's slot) and dart/eval/acks (the archive stored it: retired), and
// writes dart/eval/jobs (each assignment: the job with worker_id and attempt set) and, for a job
// that ran out of attempts, its failure record on dart/eval/results (worker_id = the owner's id,
// the reasons as error) so that the archive accounts for it too. A thread polls the dispatcher
// every poll period; a retired or failed job's instance is disposed and its payload dropped.
// A worker counts as active only once the job writer has matched a reader of its participant:
// a job written before that match would never reach it (volatile, reliable), and would wait for
// its deadline; discovery matches the two ends independently, so "active" on dart/status can
// arrive before the match does.
//
//   DispatcherNode node(participant, {.owner_id = "orchestrator"});
//   for (auto& job : jobs) node.Submit(job);
//   node.WaitUntilDone(std::chrono::minutes(10));
//   node.Clear();  // the next iteration
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "dart/dds/participant.h"
#include "dart/dds/pubsub.h"
#include "dart/dispatch/dispatcher.h"
#include "evalPubSubTypes.h"
#include "statusPubSubTypes.h"

namespace dart::dispatch {

struct DispatcherNodeOptions {
  DispatcherOptions dispatch;
  std::string owner_id;                   // the owning service's id: failure records carry it
  std::string worker_kind = "evaluator";  // ServiceStatus.kind of the workers
  std::string archive_kind = "archive";   // and of the archive
  std::chrono::milliseconds poll_period{100};
};

class DispatcherNode {
 public:
  // Called on Fast DDS listener threads (or, for a writer in this process, in the writer's
  // thread: Fast DDS delivers within a process at once); keep them short and hold no lock that
  // the writer side may hold.
  struct Callbacks {
    std::function<void(const dart::msg::EvalResult&)> on_result;
    std::function<void(const dart::msg::EvalAck&, JobState)> on_ack;  // state after the ack
  };

  DispatcherNode(std::shared_ptr<dds::Participant> participant, DispatcherNodeOptions options,
                 Callbacks callbacks = {});
  ~DispatcherNode();
  DispatcherNode(const DispatcherNode&) = delete;
  DispatcherNode& operator=(const DispatcherNode&) = delete;

  // Queues a job (its worker_id and attempt are set on each assignment; its deadline follows
  // from the clip's length). Throws dart::Error for an id already in the set.
  void Submit(dart::msg::EvalJob job);
  // A job that cannot run: recorded as failed with the reason (its failure record carries the
  // job's identity), without being assigned.
  void SubmitFailed(dart::msg::EvalJob job, const std::string& reason);
  // Waits until every submitted job is retired or failed; false on timeout.
  bool WaitUntilDone(std::chrono::milliseconds timeout);
  // Waits until `n` workers are alive and active; false on timeout.
  bool WaitForWorkers(int n, std::chrono::milliseconds timeout);
  bool Done() const;
  bool ArchiveAlive() const;
  DispatchCounts Counts() const;
  std::vector<WorkerLoad> Workers() const;
  std::vector<Failure> Failures() const;  // the failed jobs of the current set
  void SetPaused(bool paused);
  // Starts a new set (throws unless Done()).
  void Clear();

 private:
  struct Service {
    std::string id, kind;
  };
  void OnStatus(const dart::msg::ServiceStatus& status, const dds::fdds::SampleInfo& info);
  void OnStatusGone(const eprosima::fastrtps::rtps::InstanceHandle_t& handle, bool writer,
                    const std::string& why);
  void OnResult(const dart::msg::EvalResult& result);
  void OnAck(const dart::msg::EvalAck& ack);
  void PollLoop();
  void PollOnce();

  DispatcherNodeOptions options_;
  Callbacks callbacks_;
  std::shared_ptr<dds::Participant> participant_;

  mutable std::mutex mutex_;  // guards everything below except the endpoints
  std::condition_variable cv_;
  Dispatcher dispatcher_;
  std::map<std::string, dart::msg::EvalJob> payloads_;  // open jobs
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, Service> by_instance_, by_writer_;
  std::set<std::string> unmatched_;  // workers that report active whose job reader is unmatched
  bool stop_ = false;

  std::unique_ptr<dds::Publisher<dart::msg::EvalJobPubSubType>> jobs_;
  std::unique_ptr<dds::Publisher<dart::msg::EvalResultPubSubType>> records_;
  std::unique_ptr<dds::Subscriber<dart::msg::ServiceStatusPubSubType>> status_;
  std::unique_ptr<dds::Subscriber<dart::msg::EvalResultPubSubType>> results_;
  std::unique_ptr<dds::Subscriber<dart::msg::EvalAckPubSubType>> acks_;
  std::thread poller_;
};

}  // namespace dart::dispatch
