// The orchestrator service: Algorithm 1 of the paper over the other services, with the
// dispatcher of the job protocol (dispatch::DispatcherNode).
//
//   1. the run's state from the archive (ArchiveStats.pipeline_json): a fresh run, or where a
//      restarted one goes on (RunState); every orchestrator start is a new epoch;
//   2. seeds (lines 1-7): kinematically feasible ones are jobs like any other (rolled out,
//      archived when F >= tau_f), dynamically feasible ones go to the archive as they are;
//   3. generator pretraining on the archive (line 8), a TrainRequest to the trainer;
//   4. per generation and iteration (lines 9-17): a GoalRequest to the archive (N_sampled goals
//      from the curriculum), the generator's candidates (dart/eval/candidates) dispatched to the
//      evaluators until every job is retired or failed, the generator retrained; after a
//      generation's iterations the tracker step;
//   5. after each step the state goes to the archive (PipelineState.resume_json), so that a
//      restart continues from the last completed step.
// PipelineCommand pause (nothing new is assigned or started; jobs in flight finish), resume and
// stop (the run ends at once; what is not completed is redone on the next start). Progress is
// published on dart/pipeline/state on each change of phase or job counts (within 0.2 s, at most
// 10 a second) and every second.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "archivePubSubTypes.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/service.h"
#include "dart/dispatch/dispatcher_node.h"
#include "dart/orchestrator/pipeline_options.h"
#include "dart/orchestrator/run_state.h"
#include "evalPubSubTypes.h"
#include "goalPubSubTypes.h"
#include "modelPubSubTypes.h"
#include "pipelinePubSubTypes.h"
#include "statusPubSubTypes.h"

namespace dart::orchestrator {

enum class Outcome { kRunning, kDone, kStopped, kFailed };
const char* ToString(Outcome outcome);

class OrchestratorService : public dds::Service {
 public:
  OrchestratorService(dds::ServiceOptions service, PipelineOptions options);
  ~OrchestratorService() override;

  // Waits until the run has ended; its outcome (kRunning on timeout).
  Outcome WaitUntilFinished(std::chrono::milliseconds timeout);
  Outcome outcome() const;
  std::string failure() const;  // why it failed ("" otherwise)
  RunState state() const;

 protected:
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;
  void OnShutdown() override;

 private:
  struct Stopped {};  // thrown by a wait when the run is stopped

  void Run();
  void Seed();
  void Iteration(int generation, int iteration);
  uint32_t Train(dart::msg::ModelKind kind, bool fresh, int steps, int generation, int iteration);
  // Waits (publishing progress on each change, and every second) until `done` holds; throws
  // Stopped on stop; false on timeout. Pause holds the wait's caller before new work starts
  // (WaitWhilePaused).
  bool WaitFor(const std::function<bool()>& done, double timeout_s);
  void WaitWhilePaused();
  void WaitForService(const std::string& kind, double timeout_s);
  void DispatchAll(const std::string& what);  // waits until the node's set is done, clears it
  void SetPhase(dart::msg::PipelinePhase phase, const std::string& message = "");
  void PublishState();
  // What a subscriber would see change: the phase and the job counts (PublishState stores it).
  std::string StateKey() const;
  bool StateChanged() const;         // since the last PublishState
  void SaveProgress(double step_s);  // completed-step bookkeeping + PublishState
  uint64_t NextRequestId();

  void OnCandidate(const dart::msg::EvalJob& job);
  void OnAck(const dart::msg::EvalAck& ack);
  void OnCommand(const dart::msg::PipelineCommand& command);
  void OnStatus(const dart::msg::ServiceStatus& status);

  PipelineOptions options_;
  std::unique_ptr<dispatch::DispatcherNode> node_;
  std::unique_ptr<dds::Publisher<dart::msg::PipelineStatePubSubType>> state_writer_;
  std::unique_ptr<dds::Publisher<dart::msg::GoalRequestPubSubType>> goal_requests_;
  std::unique_ptr<dds::Publisher<dart::msg::TrainRequestPubSubType>> train_requests_;
  std::unique_ptr<dds::Publisher<dart::msg::EvalResultPubSubType>> imports_;
  std::unique_ptr<dds::Subscriber<dart::msg::ArchiveStatsPubSubType>> stats_;
  std::unique_ptr<dds::Subscriber<dart::msg::GoalBatchPubSubType>> batches_;
  std::unique_ptr<dds::Subscriber<dart::msg::EvalJobPubSubType>> candidates_;
  std::unique_ptr<dds::Subscriber<dart::msg::ModelUpdatePubSubType>> models_;
  std::unique_ptr<dds::Subscriber<dart::msg::PipelineCommandPubSubType>> commands_;
  std::unique_ptr<dds::Subscriber<dart::msg::ServiceStatusPubSubType>> status_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  RunState run_;
  dart::msg::PipelinePhase phase_ = dart::msg::PipelinePhase::PHASE_IDLE;
  std::string message_;
  std::string published_key_;  // StateKey() at the last PublishState
  int generation_ = 0, iteration_ = 0;
  std::optional<dart::msg::ArchiveStats> stats_seen_;
  std::map<uint64_t, dart::msg::GoalBatch> batches_seen_;
  std::map<uint64_t, dart::msg::ModelUpdate> models_seen_;
  std::map<std::string, std::map<std::string, bool>> services_;  // kind -> id -> active
  std::string candidate_prefix_;  // the current iteration's job prefix ("" = none expected)
  std::set<std::string> candidates_seen_;
  std::set<std::string> imports_pending_;  // dynamically feasible seeds awaiting their ack
  int64_t elite_acks_ = 0;                 // acks of elites during the current step
  uint64_t request_counter_ = 0;
  uint64_t last_command_id_ = 0;
  bool paused_ = false, stop_ = false;
  Outcome outcome_ = Outcome::kRunning;
  std::string failure_;
  int64_t started_ns_ = 0;
  std::chrono::steady_clock::time_point step_start_;
  std::thread runner_;
};

}  // namespace dart::orchestrator
