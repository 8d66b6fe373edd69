// The trainer service (`dart serve trainer`, or embedded in `dart run`): answers each
// TrainRequest (dart/train/requests) with a ModelUpdate (dart/models).
//   - generator: pretraining (`fresh`: a new generator from the generator config) or a warm
//     start from the latest checkpoint, `steps` optimiser steps on the training set
//     (training_set.h) read from the run's archive; the checkpoint is saved as
//     checkpoints/generator_v<version>.pt and published whole with its SHA-256.
//   - tracker: the configured tracker is retrained when it is trainable; `wbc` (whole-body
//     control) and `playback` have nothing to train, so the step is logged and answered as
//     skipped (version 0, the reason in the note).
// At activation the latest checkpoint is published again (request 0), so that a generator that
// starts after a restart gets it. The archive is read from its file (the trainer runs where the
// run directory is). Counters: generator_trainings, tracker_skipped, train_ms, errors.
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
#include "modelPubSubTypes.h"

namespace dart::trainer {

struct TrainerOptions {
  std::filesystem::path run_dir;  // archive.sqlite (read), checkpoints/ (written)
  std::string run_name;
  generator::GeneratorOptions generator;  // of a fresh generator (pretraining)
  int max_per_bin = 4;                    // per-bin balancing of the training set
  std::string tracker = "wbc";            // the tracker the run uses
};

// checkpoints/generator_v<N>.pt with the highest N, or nullopt.
std::optional<std::pair<uint32_t, std::filesystem::path>> LatestCheckpoint(
    const std::filesystem::path& dir);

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
