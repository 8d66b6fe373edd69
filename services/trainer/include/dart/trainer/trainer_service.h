// The trainer service (`dart serve trainer`, or embedded in `dart run`): answers each
// TrainRequest (dart/train/requests) with a ModelUpdate (dart/models).
//   - generator: pretraining (`fresh`: a new generator from the generator config) or a warm
//     start from the latest checkpoint, `steps` optimiser steps on the training set
//     (training_set.h) read from the run's archive; the checkpoint is saved as
//     checkpoints/generator_v<version>.pt and published whole with its SHA-256.
//   - tracker (Algorithm 1, line 16): with the `policy` tracker, `dagger.rounds` rounds of DAgger
//     from `wbc` (common/policy_train/dagger.h) on the same training set's rollouts, warm started
//     from the latest checkpoints/policy_v<N>.npz (the first time from the checkpoint of the run's
//     tracker options); saved as checkpoints/policy_v<N+1>.npz and published whole (format
//     dart-policy) for the evaluators. `wbc` (whole-body control) and `playback` have nothing to
//     train, so the step is logged and answered as skipped (version 0, the reason in the note).
// At activation the latest checkpoints are published again (request 0), so that a generator or
// an evaluator that starts after a restart gets them. The archive is read from its file (the
// trainer runs where the run directory is). Counters: generator_trainings, tracker_trainings,
// tracker_skipped, train_ms, errors.
#pragma once

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "dart/dds/pubsub.h"
#include "dart/dds/service.h"
#include "dart/generator/options.h"
#include "dart/policy_train/dagger.h"
#include "dart/trainer/training_set.h"
#include "modelPubSubTypes.h"

namespace dart::trainer {

struct TrainerOptions {
  std::filesystem::path run_dir;  // archive.sqlite (read), checkpoints/ (written)
  std::string run_name;
  generator::GeneratorOptions generator;              // of a fresh generator (pretraining)
  int max_per_bin = 4;                                // per-bin balancing of the training set
  ClipSource generator_clips = ClipSource::kRollout;  // which clip of an elite the generator learns
  std::string tracker = "wbc";                        // the tracker the run uses
  std::string tracker_config;          // its options (YAML): `checkpoint:` for `policy`
  policy_train::DaggerOptions dagger;  // the policy's retraining (rounds per tracker step)
};

// <dir>/<prefix>_v<N><ext> with the highest N, or nullopt (generator_v3.pt, policy_v2.npz).
std::optional<std::pair<uint32_t, std::filesystem::path>> LatestCheckpoint(
    const std::filesystem::path& dir, const std::string& prefix = "generator",
    const std::string& ext = ".pt");

class TrainerService : public dds::Service {
 public:
  TrainerService(dds::ServiceOptions service, TrainerOptions options);
  ~TrainerService() override;

 protected:
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;
  void OnShutdown() override;

 private:
  void Work();
  dart::msg::ModelUpdate TrainGenerator(const dart::msg::TrainRequest& request);
  dart::msg::ModelUpdate TrainTracker(const dart::msg::TrainRequest& request);
  void Publish(const dart::msg::ModelUpdate& update);
  void RepublishLatest();

  TrainerOptions options_;
  std::unique_ptr<dds::Publisher<dart::msg::ModelUpdatePubSubType>> models_;
  std::unique_ptr<dds::Subscriber<dart::msg::TrainRequestPubSubType>> requests_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<dart::msg::TrainRequest> queue_;
  std::set<uint64_t> seen_;  // request ids answered or queued
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace dart::trainer
