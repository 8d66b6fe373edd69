#include "dart/archive_service/archive_keeper.h"

#include <fmt/format.h>

#include <algorithm>

#include "dart/archive/elite_rule.h"
#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/core/paths.h"
#include "dart/curriculum/curriculum_options.h"
#include "dart/fitness/fitness_options.h"
#include "dart/tasks/task_registry.h"

namespace dart::archive_service {
namespace {

std::string MetaKey(const std::string& run) { return "pipeline:" + run; }

}  // namespace

ArchiveKeeper::ArchiveKeeper(KeeperOptions options)
    : options_(std::move(options)), archive_(archive::Archive::Open(options_.archive)) {
  for (const std::string& task : archive_.Tasks()) State(task);
}

ArchiveKeeper::TaskState& ArchiveKeeper::State(const std::string& name) {
  auto it = tasks_.find(name);
  if (it != tasks_.end()) return it->second;
  TaskState state;
  state.task = tasks::LoadTask(name);
  // The settings the archive recorded win (a run's bins never change under it); a new task
  // records the configured ones.
  if (auto stored = archive::LoadTaskSettings(archive_, name)) {
    state.settings = *stored;
  } else {
    const curriculum::CurriculumOptions cur =
        options_.curriculum_config.empty()
            ? curriculum::CurriculumOptions::LoadDefault(name)
            : curriculum::CurriculumOptions::Load(options_.curriculum_config, name);
    const fitness::FitnessOptions fit = fitness::FitnessOptions::Load(
        options_.fitness_config.empty() ? ConfigPath("fitness/default.yaml").string()
                                        : options_.fitness_config);
    state.settings = archive::TaskSettings::FromTask(*state.task, cur, fit.TauF(name));
    archive::StoreTaskSettings(archive_, state.settings);
  }
  state.grid = state.settings.Grid();
  Rebuild(state);
  return tasks_.emplace(name, std::move(state)).first->second;
}

void ArchiveKeeper::Rebuild(TaskState& state) {
  state.curriculum = std::make_unique<curriculum::Curriculum>(*state.grid, state.settings.target,
                                                              state.settings.curriculum);
  std::vector<archive::EliteRow> elites =
      archive_.Elites(archive::EliteFilter::Task(state.settings.task));
  if (options_.deterministic) {
    std::sort(elites.begin(), elites.end(),
              [](const auto& a, const auto& b) { return a.job_id < b.job_id; });
  }
  for (const archive::EliteRow& e : elites) {
    state.curriculum->AddElite(
        Eigen::Map<const Eigen::VectorXd>(e.goal.data(), static_cast<Eigen::Index>(e.goal.size())));
  }
}

std::vector<IngestOutcome> ArchiveKeeper::Ingest(const std::vector<wire::ResultWithClips>& in) {
  std::vector<archive::Entry> entries;
  std::vector<IngestOutcome> outcomes(in.size());
  std::vector<archive::ResultRecord> records(in.size());
  entries.reserve(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    archive::ResultRecord& r = records[i];
    r = in[i].record;
    outcomes[i].job_id = r.job_id;
    archive::Entry e;
    e.source = in[i].source;
    try {
      TaskState& state = State(r.task);
      const bool imported = !r.evaluated;
      // An imported clip is its own rollout; an evaluated one needs both clips to be an elite.
      if (imported) {
        if (!in[i].rollout) Fail("imported clip without its clip");
        e.rollout = &*in[i].rollout;
      } else if (in[i].rollout && in[i].reference) {
        e.rollout = &*in[i].rollout;
        e.reference = &*in[i].reference;
      }
      archive::ApplyEliteRule(*state.grid, state.settings.tau_f, r);
      if (r.elite && e.rollout == nullptr) {
        r.elite = false;  // a result that passes the rule without its rollout stays a result
      }
    } catch (const std::exception& ex) {
      r.error = fmt::format("archive: {}{}", ex.what(), r.error.empty() ? "" : "; " + r.error);
      r.elite = false;
      r.bin = -1;
      e.rollout = e.reference = nullptr;
      outcomes[i].error = r.error;
    }
    if (!r.elite) e.rollout = e.reference = nullptr;
    e.result = r;
    entries.push_back(e);
  }
  const std::vector<archive::InsertOutcome> inserted = archive_.InsertBatch(entries);
  for (size_t i = 0; i < in.size(); ++i) {
    IngestOutcome& o = outcomes[i];
    o.inserted = inserted[i].inserted;
    o.result_id = inserted[i].result_id;
    o.elite_id = inserted[i].elite_id;
    if (o.inserted) {
      o.elite = entries[i].result.elite;
      o.stored_worker = entries[i].result.worker;
      o.stored_attempt = static_cast<uint32_t>(entries[i].result.attempt);
      if (o.elite_id >= 0) {
        const auto& goal = entries[i].result.achieved_goal;
        State(entries[i].result.task)
            .curriculum->AddElite(Eigen::Map<const Eigen::VectorXd>(
                goal.data(), static_cast<Eigen::Index>(goal.size())));
      }
    } else if (auto stored = archive_.Result(o.job_id)) {
      o.elite = stored->elite;
      o.stored_worker = stored->worker;
      o.stored_attempt = static_cast<uint32_t>(stored->attempt);
    }
  }
  return outcomes;
}

std::vector<curriculum::SampledGoal> ArchiveKeeper::Sample(const std::string& task, int n,
                                                           uint64_t seed) {
  TaskState& state = State(task);
  if (options_.deterministic) Rebuild(state);
  std::mt19937_64 rng(seed);
  return state.curriculum->Sample(n, rng);
}

TaskStats ArchiveKeeper::Stats(const std::string& task) {
  TaskState& state = State(task);
  TaskStats s;
  s.task = task;
  s.counts = state.curriculum->counts();
  s.zone_bins = s.counts.zone_bins;
  const archive::TaskCounts c = archive_.Counts(task);
  s.results = c.results;
  s.elites = c.elites;
  s.out_of_grid = c.out_of_grid;
  s.mean_fitness = c.mean_elite_fitness.value_or(0.0);
  const archive::ResumeState r = archive_.Resume();
  s.generation = r.generation;
  s.iteration = r.iteration;
  return s;
}

std::vector<std::string> ArchiveKeeper::Tasks() const {
  std::vector<std::string> out;
  for (const auto& [name, state] : tasks_) out.push_back(name);
  return out;
}

void ArchiveKeeper::SetPipelineState(const std::string& run, const std::string& json) {
  archive_.SetMeta(MetaKey(run), json);
}

std::string ArchiveKeeper::PipelineState(const std::string& run) const {
  return archive_.GetMeta(MetaKey(run)).value_or("");
}

}  // namespace dart::archive_service
