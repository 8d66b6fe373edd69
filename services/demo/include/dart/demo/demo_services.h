// Stand-in services that exercise the bus with real IDL types; `dart serve` runs them and the
// integration tests use them as real processes. They live beside the pipeline services, not in
// the DDS library.
//   heartbeat: only publishes its ServiceStatus.
//   echo:      a stand-in evaluator: answers every EvalJob addressed to it (or to nobody) with
//              an EvalResult that evaluates nothing (fitness 0, error "echo: not evaluated",
//              achieved goal = the job's goal) that carries the job's clip back as its rollout
//              and its reference (the two clips of an elite candidate's result); counts
//              jobs_received / results_sent.
//   probe:     a stand-in dispatcher: sends an EvalJob (with a small clip) to `target` every
//              period and counts jobs_sent / results_received for its own jobs.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "dart/dds/pubsub.h"
#include "dart/dds/service.h"
#include "dart/motion/clip.h"
#include "evalPubSubTypes.h"

namespace dart::demo {

using dds::Publisher;
using dds::Service;
using dds::ServiceOptions;
using dds::Subscriber;

class HeartbeatService : public Service {
 public:
  explicit HeartbeatService(ServiceOptions options);
  ~HeartbeatService() override;
};

class EchoService : public Service {
 public:
  explicit EchoService(ServiceOptions options);
  ~EchoService() override;

 protected:
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;
  void OnShutdown() override;

 private:
  void Answer(const dart::msg::EvalJob& job);
  std::unique_ptr<Publisher<dart::msg::EvalResultPubSubType>> results_;
  std::unique_ptr<Subscriber<dart::msg::EvalJobPubSubType>> jobs_;
};

struct ProbeOptions {
  std::string target;  // worker id the jobs are addressed to; "" = any worker
  std::chrono::milliseconds period{200};
  uint32_t clip_frames = 50;
};

class ProbeService : public Service {
 public:
  ProbeService(ServiceOptions options, ProbeOptions probe);
  ~ProbeService() override;

 protected:
  void OnConfigure() override;
  void OnActivate() override;
  void OnDeactivate() override;
  void OnShutdown() override;

 private:
  void SendLoop();
  ProbeOptions probe_;
  std::unique_ptr<Publisher<dart::msg::EvalJobPubSubType>> jobs_;
  std::unique_ptr<Subscriber<dart::msg::EvalResultPubSubType>> results_;
  std::thread sender_;
  std::atomic<bool> sending_{false};
  uint64_t next_job_ = 0;
};

// A clip of a slow sway: `frames` frames, 29 joints, with an object.
motion::Clip SwayClip(int frames, double fps = 50.0);

}  // namespace dart::demo
