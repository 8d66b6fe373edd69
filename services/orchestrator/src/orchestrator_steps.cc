// Algorithm 1's steps of the orchestrator service (orchestrator_service.h): Run (the run's state
// from the archive, then seeds, pretraining, generations x iterations, the tracker step), Seed,
// Train, Iteration and DispatchAll. The service's wiring, commands, waits and published state
// are in orchestrator_service.cc.
#include <fmt/format.h>

#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/orchestrator/orchestrator_service.h"
#include "dart/orchestrator/seed_jobs.h"
#include "since.h"

namespace dart::orchestrator {
namespace {

using Phase = dart::msg::PipelinePhase;
using detail::Since;
using detail::SteadyClock;

// The goal draw's seed of one iteration.
uint64_t MixSeed(uint64_t seed, int generation, int iteration) {
  uint64_t h = seed * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<uint64_t>(generation) * 0xC2B2AE3D27D4EB4Full + 0x165667B19E3779F9ull;
  h ^= static_cast<uint64_t>(iteration) * 0x27D4EB2F165667C5ull + (h << 6) + (h >> 2);
  return h;
}

}  // namespace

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
        // The next generation's jobs name the new policy (0: nothing trained, wbc).
        const uint32_t v =
            Train(dart::msg::ModelKind::MODEL_TRACKER, false, 0, g, options_.iterations - 1);
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (v > 0) run_.tracker_version = v;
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

}  // namespace dart::orchestrator
