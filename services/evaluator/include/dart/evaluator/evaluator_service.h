// The evaluator service (`dart serve evaluator`, or embedded in `dart run`): `workers` threads,
// each a JobEvaluator, take the EvalJobs addressed to this service (dart/eval/jobs, worker_id =
// its id), track and score them and publish each EvalResult (dart/eval/results). Its status
// announces free and busy slots (one per worker thread) for the dispatcher, and counts
// jobs_received, results_sent, errors, elite_candidates, rollout_ms (simulated) and busy_ms
// (the workers' wall time on jobs). Jobs beyond its slots wait in a queue, in arrival order; the
// same (job id, attempt) is evaluated once.
// Policies (issue 21): it takes the `dart-policy` ModelUpdates of dart/models (the trainer's
// retrained tracking policy), checks their SHA-256 and keeps them under work_dir; a job with the
// `policy` tracker and tracker_version N > 0 is tracked with version N of its run (waiting up to
// model_wait_s for it, else an error result), version 0 with its tracker options' checkpoint.
// Counter: models_loaded.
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
#include <utility>
#include <vector>

#include "dart/dds/pubsub.h"
#include "dart/dds/service.h"
#include "dart/evaluator/job_evaluation.h"
#include "evalPubSubTypes.h"
#include "modelPubSubTypes.h"

namespace dart::evaluator {

struct EvaluatorOptions {
  int workers = 0;                 // worker threads (slots); 0 = the machine's cores
  std::string fitness_config;      // "" = configs/fitness/default.yaml
  std::string robot_model;         // "" = configs/robots/g1_29dof.xml
  std::filesystem::path work_dir;  // received policies; "" = a directory under the temp dir
  double model_wait_s = 60;        // how long a job waits for the policy version it names
};

class EvaluatorService : public dds::Service {
 public:
  EvaluatorService(dds::ServiceOptions service, EvaluatorOptions options);
  ~EvaluatorService() override;
  int workers() const { return workers_; }

 protected:
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;
  void OnShutdown() override;

 private:
  void OnJob(const dart::msg::EvalJob& job);
  void OnModel(const dart::msg::ModelUpdate& update);
  TrackerModel ModelFor(const dart::msg::EvalJob& job);
  void Work(int index);
  void UpdateSlots();

  EvaluatorOptions options_;
  bool own_work_dir_ = false;  // made under the temp dir: removed at shutdown
  int workers_ = 1;
  std::unique_ptr<dds::Publisher<dart::msg::EvalResultPubSubType>> results_;
  std::unique_ptr<dds::Subscriber<dart::msg::EvalJobPubSubType>> jobs_;
  std::unique_ptr<dds::Subscriber<dart::msg::ModelUpdatePubSubType>> models_;

  std::mutex mutex_;
  std::condition_variable cv_;  // the job queue
  std::condition_variable
      models_cv_;  // a policy arrived (its own: a job's notify_one is the queue's)
  std::deque<dart::msg::EvalJob> queue_;
  std::set<std::pair<std::string, uint32_t>> seen_;                             // (job id, attempt)
  std::map<std::pair<std::string, uint32_t>, std::filesystem::path> policies_;  // (run, version)
  int busy_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace dart::evaluator
