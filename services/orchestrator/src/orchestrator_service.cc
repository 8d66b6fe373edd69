// The orchestrator service's wiring (orchestrator_service.h): its topics and the dispatcher node,
// the callbacks (candidates, acks, commands, status), the waits and the published PipelineState.
// Algorithm 1's steps are in orchestrator_steps.cc.
#include "dart/orchestrator/orchestrator_service.h"

#include <fmt/format.h>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/topics.h"
#include "since.h"

namespace dart::orchestrator {
namespace {

using Phase = dart::msg::PipelinePhase;
using detail::Since;
using detail::SteadyClock;

}  // namespace

const char* ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRunning:
      return "running";
    case Outcome::kDone:
      return "done";
    case Outcome::kStopped:
      return "stopped";
    case Outcome::kFailed:
      return "failed";
  }
  return "unknown";
}

OrchestratorService::OrchestratorService(dds::ServiceOptions service, PipelineOptions options)
    : Service(std::move(service)), options_(std::move(options)) {}

OrchestratorService::~OrchestratorService() { Shutdown(); }

void OrchestratorService::OnConfigure() {
  std::filesystem::create_directories(options_.run_dir);
  dispatch::DispatcherNode::Callbacks cb;
  cb.on_ack = [this](const dart::msg::EvalAck& ack, dispatch::JobState) { OnAck(ack); };
  node_ = std::make_unique<dispatch::DispatcherNode>(
      participant_ptr(),
      dispatch::DispatcherNodeOptions{.dispatch = options_.dispatch, .owner_id = id()}, cb);
  state_writer_ = std::make_unique<dds::Publisher<dart::msg::PipelineStatePubSubType>>(
      participant_ptr(), dds::topics::kPipelineState, dds::TopicClass::kControl);
  goal_requests_ = std::make_unique<dds::Publisher<dart::msg::GoalRequestPubSubType>>(
      participant_ptr(), dds::topics::kGoalRequests, dds::TopicClass::kGoals);
  train_requests_ = std::make_unique<dds::Publisher<dart::msg::TrainRequestPubSubType>>(
      participant_ptr(), dds::topics::kTrainRequests, dds::TopicClass::kGoals);
  imports_ = std::make_unique<dds::Publisher<dart::msg::EvalResultPubSubType>>(
      participant_ptr(), dds::topics::kEvalResults, dds::TopicClass::kWork);
  started_ns_ = dds::NowNs();
}

void OrchestratorService::OnActivate() {
  dds::Subscriber<dart::msg::ArchiveStatsPubSubType>::Callbacks scb;
  scb.on_sample = [this](const dart::msg::ArchiveStats& s, const dds::fdds::SampleInfo&) {
    if (s.run_name() != options_.run_name || s.task() != options_.task) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stats_seen_ = s;
    }
    cv_.notify_all();
  };
  stats_ = std::make_unique<dds::Subscriber<dart::msg::ArchiveStatsPubSubType>>(
      participant_ptr(), dds::topics::kArchiveStats, dds::TopicClass::kControl, scb);
  dds::Subscriber<dart::msg::GoalBatchPubSubType>::Callbacks bcb;
  bcb.on_sample = [this](const dart::msg::GoalBatch& b, const dds::fdds::SampleInfo&) {
    if (b.run_name() != options_.run_name) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      batches_seen_[b.batch_id()] = b;
    }
    cv_.notify_all();
  };
  batches_ = std::make_unique<dds::Subscriber<dart::msg::GoalBatchPubSubType>>(
      participant_ptr(), dds::topics::kGoals, dds::TopicClass::kGoals, bcb);
  dds::Subscriber<dart::msg::EvalJobPubSubType>::Callbacks ccb;
  ccb.on_sample = [this](const dart::msg::EvalJob& j, const dds::fdds::SampleInfo&) {
    OnCandidate(j);
  };
  candidates_ = std::make_unique<dds::Subscriber<dart::msg::EvalJobPubSubType>>(
      participant_ptr(), dds::topics::kCandidates, dds::TopicClass::kWork, ccb);
  dds::Subscriber<dart::msg::ModelUpdatePubSubType>::Callbacks mcb;
  mcb.on_sample = [this](const dart::msg::ModelUpdate& m, const dds::fdds::SampleInfo&) {
    if (m.run_name() != options_.run_name || m.request_id() == 0) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      dart::msg::ModelUpdate copy = m;
      copy.bytes().clear();  // the checkpoint itself is the generator's business
      models_seen_[m.request_id()] = std::move(copy);
    }
    cv_.notify_all();
  };
  models_ = std::make_unique<dds::Subscriber<dart::msg::ModelUpdatePubSubType>>(
      participant_ptr(), dds::topics::kModels, dds::TopicClass::kModels, mcb);
  dds::Subscriber<dart::msg::PipelineCommandPubSubType>::Callbacks kcb;
  kcb.on_sample = [this](const dart::msg::PipelineCommand& c, const dds::fdds::SampleInfo&) {
    OnCommand(c);
  };
  commands_ = std::make_unique<dds::Subscriber<dart::msg::PipelineCommandPubSubType>>(
      participant_ptr(), dds::topics::kPipelineCommand, dds::TopicClass::kControl, kcb);
  dds::Subscriber<dart::msg::ServiceStatusPubSubType>::Callbacks tcb;
  tcb.on_sample = [this](const dart::msg::ServiceStatus& s, const dds::fdds::SampleInfo&) {
    OnStatus(s);
  };
  status_ = std::make_unique<dds::Subscriber<dart::msg::ServiceStatusPubSubType>>(
      participant_ptr(), dds::topics::kStatus, dds::TopicClass::kStatus, tcb);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = false;
    outcome_ = Outcome::kRunning;
  }
  runner_ = std::thread([this] { Run(); });
}

void OrchestratorService::OnStatus(const dart::msg::ServiceStatus& s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    services_[s.kind().to_string()][s.service_id().to_string()] =
        s.state() == dart::msg::ServiceState::SERVICE_ACTIVE;
  }
  cv_.notify_all();
}

void OrchestratorService::OnCandidate(const dart::msg::EvalJob& candidate) {
  const std::string id = candidate.job_id().to_string();
  uint32_t tracker_version = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (candidate_prefix_.empty() || id.rfind(candidate_prefix_ + "/", 0) != 0) return;
    if (!candidates_seen_.insert(id).second) return;
    tracker_version = run_.tracker_version;
  }
  dart::msg::EvalJob job = candidate;
  job.run_name(options_.run_name);
  job.tracker(options_.tracker);
  job.tracker_version(tracker_version);
  job.tracker_config(options_.tracker_config);
  job.tau_f(options_.tau_f);
  job.attempt(0);
  try {
    node_->Submit(std::move(job));
  } catch (const Error& e) {
    spdlog::warn("orchestrator {}: candidate {}: {}", this->id(), id, e.what());
  }
  cv_.notify_all();
}

void OrchestratorService::OnAck(const dart::msg::EvalAck& ack) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    imports_pending_.erase(ack.job_id().to_string());
    if (ack.elite()) ++elite_acks_;
  }
  cv_.notify_all();
}

void OrchestratorService::OnCommand(const dart::msg::PipelineCommand& c) {
  if (!c.run_name().empty() && c.run_name() != options_.run_name) return;
  // Commands are kept for late readers: one from before this start is history, not an order.
  if (c.issued_ns() < started_ns_) return;
  bool pause = false, resume = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (c.command_id() != 0 && c.command_id() == last_command_id_) return;
    last_command_id_ = c.command_id();
    switch (c.command()) {
      case dart::msg::PipelineCommandKind::PIPELINE_PAUSE:
        paused_ = pause = true;
        break;
      case dart::msg::PipelineCommandKind::PIPELINE_RESUME:
      case dart::msg::PipelineCommandKind::PIPELINE_START:
        paused_ = false;
        resume = true;
        break;
      case dart::msg::PipelineCommandKind::PIPELINE_STOP:
      case dart::msg::PipelineCommandKind::PIPELINE_SHUTDOWN:
        stop_ = true;
        break;
      case dart::msg::PipelineCommandKind::PIPELINE_CHECKPOINT:
        break;
    }
  }
  spdlog::info("orchestrator {}: command {} from {}", id(), static_cast<int>(c.command()),
               c.issuer().to_string());
  if (pause) node_->SetPaused(true);
  if (resume) node_->SetPaused(false);
  cv_.notify_all();
  PublishState();
}

uint64_t OrchestratorService::NextRequestId() {
  std::lock_guard<std::mutex> lock(mutex_);
  return (static_cast<uint64_t>(run_.epoch) << 32) | ++request_counter_;
}

void OrchestratorService::SetPhase(Phase phase, const std::string& message) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = phase;
    message_ = message;
  }
  if (!message.empty()) spdlog::info("orchestrator {}: {}", id(), message);
  PublishState();
}

std::string OrchestratorService::StateKey() const {
  const dispatch::DispatchCounts c = node_->Counts();
  std::lock_guard<std::mutex> lock(mutex_);
  return fmt::format("{} {} {} {} {} {} {} {} {} {}", static_cast<int>(phase_), paused_,
                     generation_, iteration_, c.jobs, c.queued, c.assigned, c.awaiting_ack,
                     c.retired, c.failed);
}

bool OrchestratorService::StateChanged() const {
  const std::string key = StateKey();
  std::lock_guard<std::mutex> lock(mutex_);
  return key != published_key_;
}

void OrchestratorService::PublishState() {
  {
    const std::string key = StateKey();
    std::lock_guard<std::mutex> lock(mutex_);
    published_key_ = key;
  }
  if (state_writer_ == nullptr) return;
  dart::msg::PipelineState s;
  const dispatch::DispatchCounts counts = node_->Counts();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.run_name(options_.run_name);
    s.task(options_.task);
    s.generation(static_cast<uint32_t>(generation_));
    s.iteration(static_cast<uint32_t>(iteration_));
    s.generations(static_cast<uint32_t>(options_.generations));
    s.iterations(static_cast<uint32_t>(options_.iterations));
    s.phase(paused_ && phase_ != Phase::PHASE_DONE && phase_ != Phase::PHASE_FAILED
                ? Phase::PHASE_PAUSED
                : phase_);
    s.last_command_id(last_command_id_);
    s.started_ns(started_ns_);
    s.updated_ns(dds::NowNs());
    s.message(message_);
    s.candidates(candidates_seen_.size());
    s.resume_json(run_.epoch > 0 ? run_.ToJson() : "");
    const int total = options_.generations * options_.iterations;
    const int left = total - run_.completed_iterations;
    s.eta_s(run_.completed_iterations > 0
                ? run_.elapsed_s / run_.completed_iterations * std::max(0, left)
                : -1.0);
  }
  s.jobs(static_cast<uint64_t>(counts.jobs));
  s.queued(static_cast<uint64_t>(counts.queued));
  s.in_flight(static_cast<uint64_t>(counts.assigned + counts.awaiting_ack + counts.failing));
  s.retired(static_cast<uint64_t>(counts.retired));
  s.failed(static_cast<uint64_t>(counts.failed));
  for (const dispatch::WorkerLoad& w : node_->Workers()) {
    dart::msg::WorkerProgress p;
    p.worker_id(w.id);
    p.alive(w.alive);
    p.capacity(static_cast<uint32_t>(w.capacity));
    p.in_flight(static_cast<uint32_t>(w.in_flight));
    p.results(static_cast<uint64_t>(w.results));
    p.oldest_job_s(w.oldest_s);
    s.workers().push_back(p);
  }
  try {
    state_writer_->Write(s);
  } catch (const Error& e) {
    spdlog::warn("orchestrator {}: {}", id(), e.what());
  }
}

bool OrchestratorService::WaitFor(const std::function<bool()>& done, double timeout_s) {
  const auto start = SteadyClock::now();
  auto published = start;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(200), [&] { return stop_ || done(); });
      if (stop_) throw Stopped{};
      if (done()) return true;
    }
    if (Since(start) > timeout_s) return false;
    const double quiet = Since(published);
    if (quiet >= 1.0 || (quiet >= 0.1 && StateChanged())) {
      PublishState();
      published = SteadyClock::now();
    }
  }
}

void OrchestratorService::WaitWhilePaused() {
  WaitFor([this] { return !paused_; }, 1e12);
}

void OrchestratorService::WaitForService(const std::string& kind, double timeout_s) {
  const bool found = WaitFor(
      [&] {
        auto it = services_.find(kind);
        if (it == services_.end()) return false;
        for (const auto& [id, active] : it->second) {
          if (active) return true;
        }
        return false;
      },
      timeout_s);
  if (!found)
    Fail("no active {} service on domain {} within {:.0f} s", kind, options_.domain, timeout_s);
}

void OrchestratorService::SaveProgress(double step_s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    run_.elapsed_s += step_s;
  }
  PublishState();
}

Outcome OrchestratorService::WaitUntilFinished(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, timeout, [this] { return outcome_ != Outcome::kRunning; });
  return outcome_;
}

Outcome OrchestratorService::outcome() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outcome_;
}

std::string OrchestratorService::failure() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failure_;
}

RunState OrchestratorService::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return run_;
}

void OrchestratorService::OnDeactivate() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (runner_.joinable()) runner_.join();
  status_.reset();
  commands_.reset();
  models_.reset();
  candidates_.reset();
  batches_.reset();
  stats_.reset();
}

void OrchestratorService::OnShutdown() {
  if (runner_.joinable()) OnDeactivate();
  if (state_writer_) state_writer_->WaitForAcknowledgments(std::chrono::milliseconds(1000));
  imports_.reset();
  train_requests_.reset();
  goal_requests_.reset();
  state_writer_.reset();
  node_.reset();
}

}  // namespace dart::orchestrator
