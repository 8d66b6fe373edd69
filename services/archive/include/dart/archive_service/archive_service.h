// The archive service (`dart serve archive`, or embedded in `dart run`): owns the run's archive
// and curricula (ArchiveKeeper) and
//   - ingests every EvalResult (dart/eval/results) in batches, one transaction each, and then
//     acknowledges each one on dart/eval/acks (EvalAck: stored, duplicate, elite; a result is
//     acknowledged only after its transaction committed);
//   - answers each GoalRequest (dart/goals/requests) with a GoalBatch (dart/goals) drawn from the
//     task's curriculum with the request's seed;
//   - keeps the orchestrator's resume state: every PipelineState (dart/pipeline/state) whose
//     resume_json changed is stored in the archive, and the task's report (report/) is rebuilt;
//   - publishes ArchiveStats per task (dart/archive/stats, transient-local) with coverage, counts
//     and the stored pipeline state, after every batch (at most every stats period) and draw.
// Counters: results_received, results_stored, duplicates, elites, acks_sent, goal_batches,
// reports.
#pragma once

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "archivePubSubTypes.h"
#include "dart/archive_service/archive_keeper.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/service.h"
#include "evalPubSubTypes.h"
#include "goalPubSubTypes.h"
#include "pipelinePubSubTypes.h"

namespace dart::archive_service {

struct ArchiveServiceOptions {
  std::filesystem::path run_dir;   // archive.sqlite and report/ live here
  std::string run_name;            // the run it serves (requests of other runs are ignored)
  std::vector<std::string> tasks;  // published in ArchiveStats from the start (the orchestrator
                                   // reads its resume state there)
  KeeperOptions keeper;            // keeper.archive defaults to run_dir/archive.sqlite
  bool reports = true;             // rebuild report/ when the orchestrator's state changes
  int max_batch = 64;              // results per transaction
  std::chrono::milliseconds stats_period{1000};
};

class ArchiveService : public dds::Service {
 public:
  ArchiveService(dds::ServiceOptions service, ArchiveServiceOptions options);
  ~ArchiveService() override;

 protected:
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;
  void OnShutdown() override;

 private:
  void IngestLoop();
  void ReportLoop();
  void OnGoalRequest(const dart::msg::GoalRequest& request);
  void OnPipelineState(const dart::msg::PipelineState& state);
  void PublishStats(const std::string& task);

  ArchiveServiceOptions options_;
  std::unique_ptr<ArchiveKeeper> keeper_;
  std::mutex keeper_mutex_;  // one caller of the keeper at a time

  std::unique_ptr<dds::Publisher<dart::msg::EvalAckPubSubType>> acks_;
  std::unique_ptr<dds::Publisher<dart::msg::GoalBatchPubSubType>> goals_;
  std::unique_ptr<dds::Publisher<dart::msg::ArchiveStatsPubSubType>> stats_;
  std::unique_ptr<dds::Subscriber<dart::msg::EvalResultPubSubType>> results_;
  std::unique_ptr<dds::Subscriber<dart::msg::GoalRequestPubSubType>> requests_;
  std::unique_ptr<dds::Subscriber<dart::msg::PipelineStatePubSubType>> pipeline_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<dart::msg::EvalResult> queue_;
  bool stop_ = false;
  bool report_wanted_ = false;
  std::string last_resume_json_;
  std::map<std::string, std::chrono::steady_clock::time_point> stats_sent_;
  std::thread ingest_, reporter_;
};

}  // namespace dart::archive_service
