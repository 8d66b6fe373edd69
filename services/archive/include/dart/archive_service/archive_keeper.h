// What the archive service does, without DDS: the run's archive (common/archive) and one
// curriculum per task (common/curriculum), kept in step. Results go in with the elite rule and
// relabelling (archive::ApplyEliteRule under the task's recorded grid and tau_f), idempotent by
// job id; every new elite moves its task's distance field; goals are drawn from the field with
// a generator seeded from the request (the draw is a function of the seed and the elites); the
// orchestrator's resume state is kept in the archive's meta table.
//
//   ArchiveKeeper keeper({.archive = "runs/x/archive.sqlite"});
//   auto outcomes = keeper.Ingest(results);     // one transaction
//   auto goals = keeper.Sample("pick_place", 64, seed);
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "dart/archive/archive.h"
#include "dart/archive/task_settings.h"
#include "dart/curriculum/curriculum.h"
#include "dart/tasks/task.h"
#include "dart/wire/result_message.h"

namespace dart::archive_service {

struct KeeperOptions {
  std::filesystem::path archive;  // the SQLite file (created when absent)
  std::string curriculum_config;  // "" = configs/curriculum/default.yaml
  std::string fitness_config;     // "" = configs/fitness/default.yaml (tau_f per task)
  // Before every draw, rebuild the task's field from its elites in job-id order, so that the
  // draw does not depend on the order results arrived in (--processes vs embedded).
  bool deterministic = false;
};

// What happened to one result.
struct IngestOutcome {
  std::string job_id;
  bool inserted = false;  // false: the job id was stored before (a duplicate; nothing changed)
  bool elite = false;     // the stored result is an elite
  int64_t result_id = -1, elite_id = -1;
  std::string stored_worker;  // the worker of the stored result
  uint32_t stored_attempt = 0;
  std::string error;  // the result could not be kept as sent (stored as an error row)
};

// The counts of one task now (ArchiveStats).
struct TaskStats {
  std::string task;
  curriculum::CoverageCounts counts;
  std::array<int64_t, curriculum::kZones> zone_bins{};
  int64_t results = 0, elites = 0, out_of_grid = 0;
  double mean_fitness = 0;
  int generation = 0, iteration = 0;  // of the latest result
};

class ArchiveKeeper {
 public:
  explicit ArchiveKeeper(KeeperOptions options);

  // Inserts every result in one transaction (a result that cannot be kept as sent, e.g. an
  // unknown task or an elite candidate whose goal has the wrong size, is stored as an error row
  // without clips, so that every job is still accounted for). Throws dart::Error only when the
  // archive itself fails (the caller acknowledges nothing then).
  std::vector<IngestOutcome> Ingest(const std::vector<wire::ResultWithClips>& results);

  // n goals of `task` from its curriculum, drawn with std::mt19937_64(seed).
  std::vector<curriculum::SampledGoal> Sample(const std::string& task, int n, uint64_t seed);

  TaskStats Stats(const std::string& task);
  std::vector<std::string> Tasks() const;  // tasks with results or draws so far

  void SetPipelineState(const std::string& run, const std::string& json);
  std::string PipelineState(const std::string& run) const;  // "" when none

  const archive::Archive& archive() const { return archive_; }
  archive::Archive& archive() { return archive_; }

 private:
  struct TaskState {
    std::unique_ptr<tasks::Task> task;
    archive::TaskSettings settings;
    std::optional<tasks::BinGrid> grid;
    std::unique_ptr<curriculum::Curriculum> curriculum;
  };
  TaskState& State(const std::string& task);
  void Rebuild(TaskState& state);

  KeeperOptions options_;
  archive::Archive archive_;
  std::map<std::string, TaskState> tasks_;
};

}  // namespace dart::archive_service
