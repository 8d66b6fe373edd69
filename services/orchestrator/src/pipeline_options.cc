#include "dart/orchestrator/pipeline_options.h"

#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/dds/participant.h"
#include "dart/fitness/fitness_options.h"
#include "dart/seeds/seed_maker.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/tracker.h"

namespace dart::orchestrator {
namespace fs = std::filesystem;
namespace {

fs::path SharedPath(const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() ? p : SharedDir() / p;
}

// A section as YAML text ("" when absent or empty), after checking its keys by building the
// tracker from it.
std::string TrackerOptionsText(const Config& parent, const std::string& key,
                               const std::string& tracker) {
  if (!parent.Has(key)) return "";
  const Config section = parent.Section(key);
  tracking::MakeTracker(tracker, section);  // unknown keys fail now
  if (section.Keys().empty()) return "";
  YAML::Emitter out;
  out << section.node();
  return out.c_str();
}

// Every leaf of `set` as an override of `file` ("a.b: 1" and "a: {b: 1}" alike); the generator's
// own reader then checks the keys.
void ApplyOverrides(const Config& set, const std::string& prefix, Config& file) {
  for (const std::string& key : set.Keys()) {
    if (set.node()[key].IsMap()) {
      ApplyOverrides(set.Section(key), prefix + key + ".", file);
      continue;
    }
    set.Declare({key});
    YAML::Emitter value;
    value << YAML::Flow << set.node()[key];
    file.ApplyOverride(prefix + key + "=" + value.c_str());
  }
}

// The generator's options: its YAML (generator.config) with the overrides of generator.set.
generator::GeneratorOptions ReadGenerator(const Config& g) {
  Config file = Config::Load(ConfigPath(g.GetString("config", "generator/default.yaml")).string());
  if (g.Has("set")) ApplyOverrides(g.Section("set"), "", file);
  return generator::GeneratorOptions::FromConfig(file);
}

// The policy's retraining: its DAgger file (trainer.policy.config) with the overrides of
// trainer.policy.set, and trainer.policy.rounds rounds per tracker step.
policy_train::DaggerOptions ReadPolicyTraining(const Config& t) {
  Config file = Config::Load(ConfigPath(t.GetString("config", "policy/dagger.yaml")).string());
  if (t.Has("set")) ApplyOverrides(t.Section("set"), "", file);
  policy_train::DaggerOptions o = policy_train::DaggerOptions::FromConfig(file);
  o.rounds = static_cast<int>(t.GetInt("rounds", 2, Range::Between(1, 100000)));
  return o;
}

}  // namespace

const char* ToString(Feasibility f) {
  return f == Feasibility::kKinematic ? "kinematic" : "dynamic";
}

PipelineOptions PipelineOptions::FromConfig(const Config& cfg) {
  PipelineOptions o;
  o.config_file = cfg.file();
  const Config run = cfg.Section("run");
  o.run_name = run.GetString("name");
  if (o.run_name.empty() || o.run_name.find('/') != std::string::npos) {
    Fail("{}: run.name '{}' must be a non-empty name without '/'", cfg.file(), o.run_name);
  }
  o.run_dir = fs::path(run.GetString("dir", "runs")) / o.run_name;
  o.task = cfg.GetEnum("task", tasks::TaskNames());
  const Config seeds = cfg.Section("seeds", /*optional=*/true);
  o.authored_seeds = seeds.GetBool("authored", true);
  o.seeds_config = seeds.GetString("config", "seeds/default.yaml");
  if (o.authored_seeds) {
    const auto& names = seeds::SeedTaskNames();
    if (std::find(names.begin(), names.end(), o.task) == names.end()) {
      Fail("{}: seeds.authored: task '{}' has no seed script (one of {})", cfg.file(), o.task,
           fmt::join(names, ", "));
    }
    ConfigPath(o.seeds_config);  // exists
  }
  const Config eval = cfg.Section("eval", /*optional=*/true);
  o.tracker = eval.GetEnum("tracker", tracking::TrackerNames(), "wbc");
  if (seeds.Has("files")) {
    for (const Config& s : seeds.Sections("files")) {
      SeedFile f;
      f.file = SharedPath(s.GetString("file"));
      if (!fs::exists(f.file)) Fail("{}: seed file {} does not exist", cfg.file(), f.file.string());
      f.feasible = s.GetEnum("feasible", {"kinematic", "dynamic"}, "kinematic") == "dynamic"
                       ? Feasibility::kDynamic
                       : Feasibility::kKinematic;
      f.import.fps_out = s.GetDouble("fps", 50.0, Range::Between(1, 1000));
      if (s.Has("fps_in")) f.import.fps_in = s.GetDouble("fps_in", Range::Between(1, 1000));
      if (s.Has("start_s")) f.import.start_s = s.GetDouble("start_s", Range::AtLeast(0));
      if (s.Has("end_s")) f.import.end_s = s.GetDouble("end_s", Range::AtLeast(0));
      f.tracker_config = TrackerOptionsText(s, "tracker_options", o.tracker);
      o.seed_files.push_back(f);
    }
  }
  if (!o.authored_seeds && o.seed_files.empty()) {
    Fail("{}: no seeds (seeds.authored is false and seeds.files is empty)", cfg.file());
  }
  const Config loop = cfg.Section("loop", /*optional=*/true);
  o.generations = static_cast<int>(loop.GetInt("generations", 1, Range::Between(0, 1000)));
  o.iterations = static_cast<int>(loop.GetInt("iterations", 2, Range::Between(1, 10000)));
  o.samples = static_cast<int>(loop.GetInt("samples", 8, Range::Between(1, 1'000'000)));
  o.seed = static_cast<uint64_t>(loop.GetInt("seed", 1, Range::Between(0, 1e15)));
  const Config gen = cfg.Section("generator", /*optional=*/true);
  o.generator = ReadGenerator(gen);
  o.pretrain_steps =
      static_cast<int>(gen.GetInt("pretrain_steps", 200, Range::Between(1, 10'000'000)));
  o.train_steps =
      static_cast<int>(gen.GetInt("steps_per_iteration", 50, Range::Between(0, 10'000'000)));
  o.generator_batch = static_cast<int>(gen.GetInt("batch", 8, Range::Between(1, 4096)));
  if (gen.Has("max_frames")) {
    o.generator.sample.max_frames =
        static_cast<int>(gen.GetInt("max_frames", Range::Between(2, motion::kMaxClipFrames)));
  }
  const Config trainer = cfg.Section("trainer", /*optional=*/true);
  o.max_per_bin = static_cast<int>(trainer.GetInt("max_per_bin", 4, Range::Between(1, 100000)));
  o.generator_clips = trainer::ParseClipSource(
      trainer.GetEnum("generator_clips", {"rollout", "reference"}, "rollout"));
  o.policy_training = ReadPolicyTraining(trainer.Section("policy", /*optional=*/true));
  o.tracker_config = TrackerOptionsText(eval, "tracker_options", o.tracker);
  if (o.tracker_config.empty()) {  // a tracker that needs options (policy: checkpoint) says so
    tracking::MakeTracker(o.tracker, Config::Parse("", cfg.file() + " (eval.tracker_options)"));
  }
  o.fitness_config = ConfigPath(eval.GetString("fitness", "fitness/default.yaml")).string();
  o.tau_f = fitness::FitnessOptions::Load(o.fitness_config).TauF(o.task);
  o.evaluators = static_cast<int>(eval.GetInt("evaluators", 1, Range::Between(1, 256)));
  o.workers = static_cast<int>(eval.GetInt("workers", 0, Range::Between(0, 1024)));
  o.curriculum_config = ConfigPath(cfg.GetString("curriculum", "curriculum/default.yaml")).string();
  o.dispatch = dispatch::DispatcherOptions::FromConfig(cfg.Section("dispatcher", true));
  const Config timeouts = cfg.Section("timeouts", /*optional=*/true);
  o.goal_timeout_s = timeouts.GetDouble("goals_s", 60, Range::Between(1, 86400));
  o.train_timeout_s = timeouts.GetDouble("training_s", 3600, Range::Between(1, 7 * 86400));
  o.candidate_timeout_s = timeouts.GetDouble("candidates_s", 900, Range::Between(1, 7 * 86400));
  o.deterministic = cfg.GetBool("deterministic", false);
  const Config bus = cfg.Section("dds", /*optional=*/true);
  o.domain = dds::DomainIdFromEnv(
      static_cast<int>(bus.GetInt("domain", 0, Range::Between(0, dds::kMaxDomainId))));
  o.profile = bus.GetString("profile", "loopback");
  dds::ResolveProfile(o.profile);
  cfg.CheckNoUnknownKeys();
  return o;
}

PipelineOptions PipelineOptions::Load(const std::string& path,
                                      const std::vector<std::string>& overrides) {
  Config cfg = Config::Load(path);
  for (const std::string& o : overrides) cfg.ApplyOverride(o);
  return FromConfig(cfg);
}

}  // namespace dart::orchestrator
