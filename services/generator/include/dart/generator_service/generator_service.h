// The generator service (`dart serve generator`, or embedded in `dart run`): holds the current
// generator checkpoint and turns goal batches into candidate references (Algorithm 1, line 11).
//   - dart/models (ModelUpdate of kind generator): the checkpoint's bytes, checked against their
//     SHA-256, written to work_dir/generator_v<version>.pt and loaded; the newest version wins.
//   - dart/goals (GoalBatch): the goals of one iteration; once the service holds the model
//     version the batch asks for, it generates them `batch` at a time (Generator::GenerateBatch:
//     autoregressive stitching, one batched DDIM run per stitching round) and publishes each
//     candidate as an EvalJob on dart/eval/candidates (job id <job_prefix>/c<index>, unassigned)
//     for the orchestrator's dispatcher. A candidate that could not be generated is published
//     with an empty clip and the reason in its metadata, so that it is still accounted for.
// Each candidate's noise comes from the service seed and its job id alone. Counters: batches,
// candidates, generation_ms, model_version.
#pragma once

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "dart/dds/pubsub.h"
#include "dart/dds/service.h"
#include "dart/generator/generator.h"
#include "evalPubSubTypes.h"
#include "goalPubSubTypes.h"
#include "modelPubSubTypes.h"

namespace dart::generator_service {

struct GeneratorServiceOptions {
  std::string run_name;              // the run it serves (batches of other runs are ignored)
  std::filesystem::path work_dir;    // where received checkpoints are written
  std::filesystem::path checkpoint;  // optional: a checkpoint to start from (version 0)
  int batch = 8;                     // candidates per GenerateBatch call
  uint64_t seed = 1;
  int max_frames = 0;  // > 0: the length limit of a candidate (else the model's)
};

// The seed of candidate `job_id`'s noise (FNV-1a of the id, mixed with `seed`).
uint64_t CandidateSeed(uint64_t seed, const std::string& job_id);

class GeneratorService : public dds::Service {
 public:
  GeneratorService(dds::ServiceOptions service, GeneratorServiceOptions options);
  ~GeneratorService() override;
  uint32_t model_version() const;

 protected:
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;
  void OnShutdown() override;

 private:
  void OnModel(const dart::msg::ModelUpdate& update);
  void Work();
  void Generate(const dart::msg::GoalBatch& batch, const generator::Generator& gen,
                uint32_t version);

  GeneratorServiceOptions options_;
  std::unique_ptr<dds::Publisher<dart::msg::EvalJobPubSubType>> candidates_;
  std::unique_ptr<dds::Subscriber<dart::msg::GoalBatchPubSubType>> goals_;
  std::unique_ptr<dds::Subscriber<dart::msg::ModelUpdatePubSubType>> models_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::shared_ptr<const generator::Generator> generator_;
  uint32_t version_ = 0;
  bool have_model_ = false;
  std::deque<dart::msg::GoalBatch> batches_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace dart::generator_service
