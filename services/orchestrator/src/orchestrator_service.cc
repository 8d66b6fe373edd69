#include "dart/orchestrator/orchestrator_service.h"

#include <fmt/format.h>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/dds/topics.h"
#include "dart/orchestrator/seed_jobs.h"

namespace dart::orchestrator {
namespace {

using Phase = dart::msg::PipelinePhase;
using SteadyClock = std::chrono::steady_clock;

double Since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

uint64_t MixSeed(uint64_t seed, int generation, int iteration) {
  uint64_t h = seed * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<uint64_t>(generation) * 0xC2B2AE3D27D4EB4Full + 0x165667B19E3779F9ull;
  h ^= static_cast<uint64_t>(iteration) * 0x27D4EB2F165667C5ull + (h << 6) + (h >> 2);
  return h;
}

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
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (candidate_prefix_.empty() || id.rfind(candidate_prefix_ + "/", 0) != 0) return;
    if (!candidates_seen_.insert(id).second) return;
  }
  dart::msg::EvalJob job = candidate;
  job.run_name(options_.run_name);
  job.tracker(options_.tracker);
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

void OrchestratorService::PublishState() {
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
    if (Since(published) >= 1.0) {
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

void OrchestratorService::DispatchAll(const std::string& what) {
  const bool done = WaitFor([this] { return node_->Done(); }, 1e12);
  const dispatch::DispatchCounts c = node_->Counts();
  spdlog::info("orchestrator {}: {}: {} jobs, {} retired, {} failed, {} reassigned", id(), what,
               c.jobs, c.retired, c.failed, c.strikes + c.archive_reissues);
  for (const dispatch::Failure& f : node_->Failures()) {
    spdlog::warn("orchestrator {}: job {} failed after {} attempts: {}", id(), f.job_id, f.attempts,
                 f.reason);
  }
  if (done) node_->Clear();
}

void OrchestratorService::Seed() {
  WaitWhilePaused();
  SetPhase(Phase::PHASE_SEEDING, "seeding the archive");
  const SeedMessages seeds = LoadSeeds(options_, run_.generator_version);
  if (options_.authored_seeds) {
    spdlog::info("orchestrator {}: {} {} seeds ({})", id(), seeds.authored, options_.task,
                 seeds.reused ? "reused" : "authored");
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    elite_acks_ = 0;
    // Dynamically feasible seeds (DF): archived as they are, each its own rollout.
    for (const auto& m : seeds.dynamic) imports_pending_.insert(m.job_id().to_string());
  }
  const std::vector<dart::msg::EvalResult>& imports = seeds.dynamic;
  // Kinematically feasible seeds (KF): rolled out, archived when F >= tau_f.
  for (const dart::msg::EvalJob& job : seeds.kinematic) node_->Submit(job);
  auto send_imports = [&] {
    for (const auto& m : imports) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (imports_pending_.count(m.job_id().to_string()) == 0) continue;
      }
      imports_->Write(m);  // unlocked: the archive may answer in this very thread
    }
  };
  if (!imports.empty()) {
    WaitFor([this] { return node_->ArchiveAlive(); }, 1e12);
    send_imports();
    while (!WaitFor([this] { return imports_pending_.empty(); }, options_.dispatch.ack_timeout_s)) {
      WaitFor([this] { return node_->ArchiveAlive(); }, 1e12);
      send_imports();
    }
  }
  DispatchAll(fmt::format("seeds ({} kinematic, {} dynamic)", seeds.kinematic.size(),
                          seeds.dynamic.size()));
  std::lock_guard<std::mutex> lock(mutex_);
  if (elite_acks_ == 0) {
    Fail(
        "none of the {} seeds of {} became an elite (tau_f {}): nothing to train the "
        "generator on",
        seeds.kinematic.size() + seeds.dynamic.size(), options_.task, options_.tau_f);
  }
  spdlog::info("orchestrator {}: {} seed elites", id(), elite_acks_);
}

uint32_t OrchestratorService::Train(dart::msg::ModelKind kind, bool fresh, int steps,
                                    int generation, int iteration) {
  WaitWhilePaused();
  const bool gen = kind == dart::msg::ModelKind::MODEL_GENERATOR;
  SetPhase(
      gen ? Phase::PHASE_TRAINING_GENERATOR : Phase::PHASE_TRAINING_TRACKER,
      gen ? fmt::format("{} the generator ({} steps)", fresh ? "pretraining" : "retraining", steps)
          : fmt::format("the tracker step of generation {}", generation));
  dart::msg::TrainRequest r;
  r.request_id(NextRequestId());
  r.run_name(options_.run_name);
  r.task(options_.task);
  r.kind(kind);
  r.fresh(fresh);
  r.steps(static_cast<uint32_t>(steps));
  r.generation(static_cast<uint32_t>(generation));
  r.iteration(static_cast<uint32_t>(iteration));
  const auto start = SteadyClock::now();
  // Sent again every 10 s: a trainer that restarted has not heard it (it answers each id once).
  train_requests_->Write(r);
  while (!WaitFor([&] { return models_seen_.count(r.request_id()) > 0; }, 10.0)) {
    if (Since(start) > options_.train_timeout_s) {
      Fail("no trainer answered training request {} within {:.0f} s", r.request_id(),
           options_.train_timeout_s);
    }
    train_requests_->Write(r);
  }
  dart::msg::ModelUpdate u;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    u = models_seen_.at(r.request_id());
  }
  if (!u.error().empty()) Fail("trainer: {}", u.error());
  spdlog::info("orchestrator {}: {} model version {}: {}", id(), gen ? "generator" : "tracker",
               u.version(), u.note());
  return u.version();
}

void OrchestratorService::Iteration(int generation, int iteration) {
  WaitWhilePaused();
  std::string prefix;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation_ = generation;
    iteration_ = iteration;
    prefix = fmt::format("{}/g{}/i{}/e{}", options_.run_name, generation, iteration, run_.epoch);
    candidate_prefix_ = prefix;
    candidates_seen_.clear();
  }
  SetPhase(Phase::PHASE_SAMPLING_GOALS, fmt::format("generation {} iteration {}: {} goals",
                                                    generation, iteration, options_.samples));
  dart::msg::GoalRequest q;
  q.request_id(NextRequestId());
  q.run_name(options_.run_name);
  q.task(options_.task);
  q.generation(static_cast<uint32_t>(generation));
  q.iteration(static_cast<uint32_t>(iteration));
  q.count(static_cast<uint32_t>(options_.samples));
  q.seed(MixSeed(options_.seed, generation, iteration));
  q.job_prefix(prefix);
  q.generator_version(run_.generator_version);
  int tries = 0;
  while (true) {
    goal_requests_->Write(q);
    if (WaitFor([&] { return batches_seen_.count(q.request_id()) > 0; }, options_.goal_timeout_s)) {
      break;
    }
    if (++tries >= 5) Fail("no archive answered goal request {} ({} tries)", q.request_id(), tries);
  }
  dart::msg::GoalBatch batch;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    batch = batches_seen_.at(q.request_id());
    batches_seen_.erase(q.request_id());
  }
  if (!batch.error().empty()) Fail("the archive could not draw goals: {}", batch.error());
  const size_t expected = batch.goals().size();
  SetPhase(Phase::PHASE_GENERATING, fmt::format("{} candidates", expected));
  const auto asked = SteadyClock::now();
  bool evaluating = false;
  WaitFor(
      [&] {
        if (!evaluating && !candidates_seen_.empty()) {
          evaluating = true;
          phase_ = Phase::PHASE_EVALUATING;
        }
        return candidates_seen_.size() >= expected;
      },
      options_.candidate_timeout_s);
  // Candidates that never came are failed jobs, so that the iteration still accounts for them.
  for (size_t i = 0; i < expected; ++i) {
    const std::string job_id = fmt::format("{}/c{:04d}", prefix, i);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!candidates_seen_.insert(job_id).second) continue;
    }
    dart::msg::EvalJob job;
    job.job_id(job_id);
    job.run_name(options_.run_name);
    job.task(options_.task);
    job.tracker(options_.tracker);
    job.generation(static_cast<uint32_t>(generation));
    job.iteration(static_cast<uint32_t>(iteration));
    job.goal(batch.goals()[i].goal());
    job.zone(batch.goals()[i].zone());
    job.source(dart::msg::ClipSource::SOURCE_GENERATED);
    node_->SubmitFailed(
        job, fmt::format("generator: no candidate within {:.0f} s of the goals", Since(asked)));
  }
  SetPhase(Phase::PHASE_EVALUATING, fmt::format("evaluating {} candidates", expected));
  DispatchAll(fmt::format("generation {} iteration {}", generation, iteration));
  std::lock_guard<std::mutex> lock(mutex_);
  candidate_prefix_.clear();
}

void OrchestratorService::Run() {
  try {
    step_start_ = SteadyClock::now();
    SetPhase(Phase::PHASE_IDLE, "waiting for the archive");
    if (!WaitFor([this] { return stats_seen_.has_value(); }, 120)) {
      Fail("no archive service published the state of run {} task {} within 120 s",
           options_.run_name, options_.task);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      run_ = RunState::FromJson(stats_seen_->pipeline_json());
      ++run_.epoch;
    }
    if (run_.done) {
      SetPhase(Phase::PHASE_DONE, "the run is complete already");
      std::lock_guard<std::mutex> lock(mutex_);
      outcome_ = Outcome::kDone;
      cv_.notify_all();
      return;
    }
    SetPhase(Phase::PHASE_IDLE,
             fmt::format("epoch {}: {}", run_.epoch,
                         run_.epoch == 1 ? "a new run"
                                         : fmt::format("resuming at generation {} iteration {}",
                                                       run_.next_generation, run_.next_iteration)));
    WaitForService("trainer", 120);
    WaitForService("generator", 120);
    if (!node_->WaitForWorkers(1, std::chrono::seconds(120))) {
      Fail("no active evaluator on domain {} within 120 s", options_.domain);
    }
    if (!run_.seeded) {
      Seed();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        run_.seeded = true;
      }
      SaveProgress(Since(step_start_));
      step_start_ = SteadyClock::now();
    }
    if (!run_.pretrained) {
      const uint32_t v =
          Train(dart::msg::ModelKind::MODEL_GENERATOR, true, options_.pretrain_steps, 0, 0);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        run_.generator_version = v;
        run_.pretrained = true;
      }
      SaveProgress(Since(step_start_));
      step_start_ = SteadyClock::now();
    }
    for (int g = run_.next_generation; g < options_.generations; ++g) {
      for (int k = run_.next_iteration; k < options_.iterations; ++k) {
        Iteration(g, k);
        // Without retraining (steps_per_iteration 0, the one-shot baseline) the model stays.
        const uint32_t v = options_.train_steps > 0 ? Train(dart::msg::ModelKind::MODEL_GENERATOR,
                                                            false, options_.train_steps, g, k)
                                                    : run_.generator_version;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          run_.generator_version = v;
          ++run_.completed_iterations;
          if (k + 1 < options_.iterations) {
            run_.next_iteration = k + 1;
          } else {
            run_.next_generation = g + 1;
            run_.next_iteration = 0;
            run_.tracker_pending = true;
          }
        }
        SaveProgress(Since(step_start_));
        step_start_ = SteadyClock::now();
      }
      if (run_.tracker_pending) {
        Train(dart::msg::ModelKind::MODEL_TRACKER, false, 0, g, options_.iterations - 1);
        {
          std::lock_guard<std::mutex> lock(mutex_);
          run_.tracker_pending = false;
        }
        SaveProgress(Since(step_start_));
        step_start_ = SteadyClock::now();
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      run_.done = true;
    }
    SetPhase(Phase::PHASE_DONE, fmt::format("done: {} generations x {} iterations",
                                            options_.generations, options_.iterations));
    std::lock_guard<std::mutex> lock(mutex_);
    outcome_ = Outcome::kDone;
  } catch (const Stopped&) {
    SetPhase(Phase::PHASE_IDLE, "stopped");
    std::lock_guard<std::mutex> lock(mutex_);
    outcome_ = Outcome::kStopped;
  } catch (const std::exception& e) {
    SetPhase(Phase::PHASE_FAILED, e.what());
    spdlog::error("orchestrator {}: {}", id(), e.what());
    std::lock_guard<std::mutex> lock(mutex_);
    outcome_ = Outcome::kFailed;
    failure_ = e.what();
  }
  cv_.notify_all();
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
