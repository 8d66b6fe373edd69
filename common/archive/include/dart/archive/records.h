// What the archive stores (docs/archive.md): a result for every evaluated job, and for an elite
// its rollout and reference. Plain data; archive.h reads and writes them.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dart/curriculum/distance_field.h"
#include "dart/motion/clip.h"

namespace dart::archive {

// Where an elite came from: a seed rolled out in physics (Algorithm 1, KF branch), a generated
// reference rolled out in physics, or a clip imported as dynamically feasible (DF branch: it
// is its own rollout).
enum class EliteSource { kSeed, kGenerated, kImported };
const char* ToString(EliteSource source);  // "seed", "generated", "imported"
EliteSource EliteSourceFromString(const std::string& name);

// One evaluated job: everything needed to account for every job issued.
struct ResultRecord {
  std::string job_id;  // unique: inserting a result with an id already stored changes nothing
  int attempt = 0;
  std::string worker;  // the evaluator that ran it ("" for a local evaluation)
  std::string task;
  std::string tracker;
  std::vector<double> requested_goal;    // the goal the reference was made for (may be empty)
  std::vector<double> achieved_goal;     // the goal the rollout reached; empty when unknown
  std::optional<curriculum::Zone> zone;  // the zone the requested goal was sampled from
  int64_t bin = -1;                      // the achieved goal's bin; -1 when none
  bool out_of_grid = false;              // the achieved goal left the grid: it enters no bin
  bool evaluated = true;                 // false: imported as dynamically feasible, not scored
  double fitness = 0, product = 0, gate = 0;
  std::array<double, 7> terms{};  // pos, vel, contact, root_pos, root_ori, leg, obj
  bool fell = false;
  std::string fall_reason;
  double tracked_s = 0, clip_s = 0;
  std::string error;  // non-empty: the job could not be evaluated
  bool elite = false;
  int generation = 0, iteration = 0;
  int64_t generator_version = 0, tracker_version = 0;
  double wall_s = 0;
  int64_t created_ns = 0;  // when it was recorded; 0 on insert: now
};

// One insert: a result and, when it is an elite, the clips to keep.
struct Entry {
  ResultRecord result;
  EliteSource source = EliteSource::kGenerated;
  const motion::Clip* rollout = nullptr;    // required for an elite
  const motion::Clip* reference = nullptr;  // null: the rollout is its own reference (imported)
};

struct InsertOutcome {
  bool inserted = false;   // false: the job id was already there (nothing changed)
  int64_t result_id = -1;  // the stored result's id (also for a duplicate)
  int64_t elite_id = -1;   // the new elite's id, -1 when none; ids give the discovery order
};

// An elite without its clips.
struct EliteRow {
  int64_t id = -1;  // increasing in insertion order
  int64_t result_id = -1;
  std::string job_id;
  std::string task;
  int64_t bin = -1;
  std::vector<double> goal;            // the achieved goal it was archived under
  std::vector<double> requested_goal;  // the goal it was generated for
  EliteSource source = EliteSource::kGenerated;
  bool evaluated = true;
  double fitness = 0;
  double obj = 0;  // the object-pose term R_obj (Table I's object stability)
  std::optional<curriculum::Zone> zone;
  int generation = 0, iteration = 0;
  int64_t created_ns = 0;
  int64_t rollout_bytes = 0, reference_bytes = 0;
};

struct EliteClips {
  motion::Clip rollout;
  motion::Clip reference;  // the rollout again when none was stored (imported clips)
  bool has_reference = false;
};

struct EliteFilter {
  std::string task;  // "" = every task
  std::optional<int> generation;
  std::optional<EliteSource> source;

  static EliteFilter Task(std::string task) {
    EliteFilter f;
    f.task = std::move(task);
    return f;
  }
};

struct ResultFilter {
  std::string task;  // "" = every task
  std::optional<int> generation, iteration;

  static ResultFilter Iteration(std::string task, int generation, int iteration) {
    ResultFilter f;
    f.task = std::move(task);
    f.generation = generation;
    f.iteration = iteration;
    return f;
  }
};

struct BinStat {
  int64_t bin = -1;
  int64_t elites = 0;
  int64_t best_elite = -1;  // highest fitness, the earliest on ties
  double best_fitness = 0;
};

// The first elite in each bin, in the order the bins were first reached.
struct BinDiscovery {
  int64_t bin = -1;
  int64_t elite_id = -1;
  int generation = 0, iteration = 0;
  int64_t created_ns = 0;
};

// What an orchestrator needs to carry on after a restart.
struct ResumeState {
  int64_t results = 0, elites = 0;
  bool any = false;                   // false: an empty archive (start from the seeds)
  int generation = 0, iteration = 0;  // of the latest (generation, iteration) with results
  std::vector<std::string> job_ids_in_iteration;       // the jobs of that iteration already stored
  int64_t generator_version = 0, tracker_version = 0;  // the largest recorded
};

// Counts of one task for `dart archive show` and the report.
struct TaskCounts {
  std::string task;
  int64_t results = 0, evaluated = 0, errors = 0, fell = 0, out_of_grid = 0, elites = 0;
  std::map<std::string, int64_t> elites_per_source, elites_per_zone;  // zone "none": seeds
  std::map<int, int64_t> elites_per_generation, results_per_generation;
  std::optional<double> best_fitness;        // over evaluated elites
  std::optional<double> mean_elite_fitness;  // over evaluated elites
  std::optional<double> mean_elite_obj;      // object stability: mean R_obj of evaluated elites
  int64_t first_ns = 0, last_ns = 0;         // earliest and latest result
};

struct SizeInfo {
  int64_t file_bytes = 0;  // the database file and its write-ahead log
  int64_t elites = 0;
  int64_t rollout_bytes = 0, reference_bytes = 0;  // encoded clips, summed
};

}  // namespace dart::archive
