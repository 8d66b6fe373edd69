#include "dart/demo/demo_services.h"

#include <cmath>

#include "dart/core/log.h"
#include "dart/dds/topics.h"
#include "dart/wire/clip_message.h"

namespace dart::demo {

using dds::NowNs;
using dds::TopicClass;
namespace topics = dds::topics;

motion::Clip SwayClip(int frames, double fps) {
  constexpr int kJoints = 29;
  motion::Clip clip;
  clip.fps = fps;
  clip.root_pos.resize(frames, 3);
  clip.root_quat.resize(frames, 4);
  clip.joint_pos.resize(frames, kJoints);
  clip.object_pos.resize(frames, 3);
  clip.object_quat.resize(frames, 4);
  for (int t = 0; t < frames; ++t) {
    const double phase = t / fps;
    clip.root_pos.row(t) << 0.1 * std::sin(phase), 0.0, 0.79;
    clip.root_quat.row(t) << 1, 0, 0, 0;
    for (int j = 0; j < kJoints; ++j) clip.joint_pos(t, j) = 0.2 * std::sin(phase + j);
    clip.object_pos.row(t) << 0.5, 0.0, 0.2;
    clip.object_quat.row(t) << 1, 0, 0, 0;
  }
  clip.metadata["source"] = "demo";
  return clip;
}

HeartbeatService::HeartbeatService(ServiceOptions options) : Service(std::move(options)) {}
HeartbeatService::~HeartbeatService() { Shutdown(); }

EchoService::EchoService(ServiceOptions options) : Service(std::move(options)) {}
EchoService::~EchoService() { Shutdown(); }

void EchoService::OnConfigure() {
  results_ = std::make_unique<Publisher<dart::msg::EvalResultPubSubType>>(
      participant_ptr(), topics::kEvalResults, TopicClass::kWork);
  SetSlots(1, 0);
}

void EchoService::OnActivate() {
  Subscriber<dart::msg::EvalJobPubSubType>::Callbacks callbacks;
  callbacks.on_sample = [this](const dart::msg::EvalJob& job, const dds::fdds::SampleInfo&) {
    if (job.worker_id().size() > 0 && job.worker_id() != id()) return;
    Count("jobs_received");
    Answer(job);
  };
  jobs_ = std::make_unique<Subscriber<dart::msg::EvalJobPubSubType>>(
      participant_ptr(), topics::kEvalJobs, TopicClass::kWork, std::move(callbacks));
}

void EchoService::Answer(const dart::msg::EvalJob& job) {
  dart::msg::EvalResult result;
  result.job_id(job.job_id());
  result.worker_id(id());
  result.attempt(job.attempt());
  result.fitness(0.0);
  result.fell(false);
  result.tracked_duration_s(0.0);
  const auto& clip = job.clip();
  result.clip_duration_s(clip.fps() > 0 ? clip.num_frames() / static_cast<double>(clip.fps()) : 0);
  result.achieved_goal(job.goal());
  // The payload of an elite candidate's result: the rollout and the reference it tracked.
  if (clip.num_frames() > 0) {
    result.rollout().push_back(clip);
    result.reference().push_back(clip);
  }
  result.error("echo: not evaluated");
  try {
    results_->Write(result);
    Count("results_sent");
  } catch (const Error& e) {
    spdlog::warn("{}: {}", id(), e.what());
  }
}

void EchoService::OnDeactivate() { jobs_.reset(); }
void EchoService::OnShutdown() {
  jobs_.reset();
  results_.reset();
}

ProbeService::ProbeService(ServiceOptions options, ProbeOptions probe)
    : Service(std::move(options)), probe_(std::move(probe)) {}
ProbeService::~ProbeService() { Shutdown(); }

void ProbeService::OnConfigure() {
  jobs_ = std::make_unique<Publisher<dart::msg::EvalJobPubSubType>>(
      participant_ptr(), topics::kEvalJobs, TopicClass::kWork);
  Subscriber<dart::msg::EvalResultPubSubType>::Callbacks callbacks;
  const std::string prefix = id() + "/";
  callbacks.on_sample = [this, prefix](const dart::msg::EvalResult& result,
                                       const dds::fdds::SampleInfo&) {
    if (std::string(result.job_id().c_str()).rfind(prefix, 0) == 0) Count("results_received");
  };
  results_ = std::make_unique<Subscriber<dart::msg::EvalResultPubSubType>>(
      participant_ptr(), topics::kEvalResults, TopicClass::kWork, std::move(callbacks));
}

void ProbeService::OnActivate() {
  sending_ = true;
  sender_ = std::thread([this] { SendLoop(); });
}

void ProbeService::SendLoop() {
  const dart::msg::MotionClip clip =
      wire::ToMessage(SwayClip(static_cast<int>(probe_.clip_frames)));
  while (sending_) {
    dart::msg::EvalJob job;
    job.job_id(fmt::format("{}/{}", id(), next_job_++));
    job.worker_id(probe_.target);
    job.task("demo");
    job.tracker("none");
    job.goal({0.5, -0.2});
    job.issued_ns(NowNs());
    job.clip(clip);
    try {
      jobs_->Write(job);
      Count("jobs_sent");
    } catch (const Error& e) {
      spdlog::warn("{}: {}", id(), e.what());
    }
    const auto deadline = std::chrono::steady_clock::now() + probe_.period;
    while (sending_ && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
}

void ProbeService::OnDeactivate() {
  sending_ = false;
  if (sender_.joinable()) sender_.join();
}

void ProbeService::OnShutdown() {
  OnDeactivate();
  results_.reset();
  jobs_.reset();
}

}  // namespace dart::demo
