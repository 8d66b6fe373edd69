// dart seeds evaluate: the seed demonstrations of every task evaluated in one go (what `dart run`
// did before the loop of Algorithm 1 ran as services); it
//   1. validates its configuration (configs/pipeline/seeds.yaml unless --config),
//   2. loads the robot model and checks it against the Unitree URDF from shared/,
//   3. imports the seed demonstrations into runs/<name>/seeds/ (50 fps, forward kinematics) and
//      scores their feasibility without simulation (report/feasibility_<seed>.json); authors the
//      kinematic seed sets of the configured tasks (dart seeds make) on first use into
//      runs/<name>/seeds/<task>_NN.npz and checks them (report/seeds_check.json),
//   4. evaluates every seed in physics with the configured tracker (rollout, every fitness term,
//      achieved goal) into runs/<name>/rollouts/ and report/eval_<seed>.json, with a picture of
//      reference and rollout side by side (report/eval_<seed>.png),
//   5. starts the embedded services on DDS (every service in this one process; today the
//      stand-ins of services/demo, which the pipeline services replace) and records
//      the DDS graph the monitor sees,
//   6. writes runs/<name>/report/metrics.json.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "bus_options.h"
#include "commands.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/log.h"
#include "dart/core/paths.h"
#include "dart/core/version.h"
#include "dart/dds/participant.h"
#include "dart/dds/service_runner.h"
#include "dart/demo/demo_services.h"
#include "dart/feasibility/clip_feasibility.h"
#include "dart/fitness/fitness_function.h"
#include "dart/monitor/graph_monitor.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/clip_stats.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/resample.h"
#include "dart/render/render_file.h"
#include "dart/robot/robot_model.h"
#include "dart/robot/urdf_compare.h"
#include "dart/seeds/seed_check.h"
#include "dart/seeds/seed_maker.h"
#include "dart/seeds/seed_set.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/tracker.h"
#include "seeds_evaluate.h"

namespace dart::cli {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct SeedSpec {
  std::string name, file, task;
  motion::ImportOptions import;
  std::optional<Config> tracker_options;  // overrides of the tracker's options for this seed
};

struct RunSpec {
  std::string name;
  fs::path dir;
  std::string model;
  std::string check_urdf;
  std::vector<SeedSpec> seeds;
  std::vector<std::string> authored_tasks;  // seed sets made by dart::seeds
  std::string seeds_config;
  std::map<std::string, Config> authored_tracker_options;  // task -> tracker option overrides
  std::string tracker;
  std::string fitness_config;
  int domain = 0;
  std::string profile;
  double discovery_s = 2.0;
};

// The tasks an imported seed may name: none (a clip without a task) first, then the task
// registry's (push, kick, handoff, pick_place).
std::vector<std::string> ImportTaskNames() {
  std::vector<std::string> names = {"none"};
  for (const std::string& n : tasks::TaskNames()) {
    if (n != "none") names.push_back(n);
  }
  return names;
}

// A path under shared/ unless absolute.
fs::path SharedPath(const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() ? p : SharedDir() / p;
}

RunSpec ReadSpec(const Config& cfg) {
  RunSpec spec;
  const Config run = cfg.Section("run");
  spec.name = run.GetString("name");
  spec.dir = run.GetString("dir", "runs");
  const Config robot = cfg.Section("robot");
  spec.model = robot.GetString("model");
  spec.check_urdf = robot.GetString("check_urdf", "");
  const Config eval = cfg.Section("eval", /*optional=*/true);
  spec.tracker = eval.GetEnum("tracker", tracking::TrackerNames(), "wbc");
  spec.fitness_config = eval.GetString("fitness", "fitness/default.yaml");
  for (const Config& s : cfg.Sections("seeds")) {
    SeedSpec seed;
    seed.name = s.GetString("name");
    seed.file = s.GetString("file");
    seed.task = s.GetEnum("task", ImportTaskNames());
    seed.import.fps_out = s.GetDouble("fps", 50.0, Range::Between(1, 1000));
    if (s.Has("fps_in")) seed.import.fps_in = s.GetDouble("fps_in", Range::Between(1, 1000));
    if (s.Has("start_s")) seed.import.start_s = s.GetDouble("start_s", Range::AtLeast(0));
    if (s.Has("end_s")) seed.import.end_s = s.GetDouble("end_s", Range::AtLeast(0));
    s.Declare({"fps_in", "start_s", "end_s"});
    if (s.Has("tracker_options")) {
      seed.tracker_options = s.Section("tracker_options");
      tracking::MakeTracker(spec.tracker, *seed.tracker_options);  // bad keys fail now
    }
    spec.seeds.push_back(seed);
  }
  const Config authored = cfg.Section("authored_seeds", /*optional=*/true);
  if (authored.Has("tasks")) spec.authored_tasks = authored.GetStrings("tasks");
  const auto check_task = [&](const char* key, const std::string& task) {
    const auto& names = seeds::SeedTaskNames();
    if (std::find(names.begin(), names.end(), task) == names.end()) {
      Fail("{}: authored_seeds.{}: '{}' has no seed script (expected one of {})", cfg.file(), key,
           task, fmt::join(names, ", "));
    }
  };
  for (const std::string& task : spec.authored_tasks) check_task("tasks", task);
  spec.seeds_config = authored.GetString("config", "seeds/default.yaml");
  // Tracker options per authored task (e.g. push: hand_forces: measured), checked now.
  const Config per_task = authored.Section("tracker_options", /*optional=*/true);
  for (const std::string& task : per_task.Keys()) {
    check_task("tracker_options", task);
    spec.authored_tracker_options.emplace(task, per_task.Section(task));
    tracking::MakeTracker(spec.tracker, spec.authored_tracker_options.at(task));
  }
  const Config bus = cfg.Section("dds");
  // $DART_DOMAIN wins over the file; both are checked here, before any work.
  spec.domain = dds::DomainIdFromEnv(
      static_cast<int>(bus.GetInt("domain", 0, Range::Between(0, dds::kMaxDomainId))));
  spec.profile = bus.GetString("profile", "default");
  dds::ResolveProfile(spec.profile);  // a missing profile fails now, not after the evaluations
  spec.discovery_s = bus.GetDouble("discovery_s", 2.0, Range::Between(0.1, 60));
  cfg.CheckNoUnknownKeys();
  return spec;
}

void WriteJson(const fs::path& path, const json& value) {
  std::ofstream out(path);
  if (!out) Fail("{}: cannot write", path.string());
  out << value.dump(2) << "\n";
}

json CheckRobot(const RunSpec& spec, const robot::RobotModel& model, const fs::path& report) {
  json out = {{"model", model.path()},
              {"total_mass_kg", model.TotalMass()},
              {"joints", model.joints().size()}};
  if (spec.check_urdf.empty()) return out;
  const fs::path urdf = SharedPath(spec.check_urdf);
  if (!fs::exists(urdf)) {
    spdlog::warn("robot: {} not found, URDF check skipped", urdf.string());
    out["urdf_check"] = "skipped";
    return out;
  }
  const robot::UrdfComparison cmp = robot::CompareWithUrdf(model, urdf.string());
  WriteJson(report / "robot_check.json", cmp.ToJson());
  if (!cmp.Agrees()) {
    Fail("robot: {} disagrees with {} in {} fields (see {})", model.path(), urdf.string(),
         cmp.mismatches, (report / "robot_check.json").string());
  }
  spdlog::info("robot: {} agrees with {} ({} declared deviations, {} merged links)",
               fs::path(model.path()).filename().string(), urdf.filename().string(), cmp.declared,
               cmp.merged);
  out["urdf_check"] = {{"urdf", urdf.string()},
                       {"agrees", true},
                       {"declared", cmp.declared},
                       {"merged", cmp.merged}};
  return out;
}

json ImportSeeds(const RunSpec& spec, const robot::RobotModel& model, const fs::path& seeds_dir) {
  json out = json::array();
  const motion::JointLimits limits = motion::G1JointLimits(model.model());
  for (const SeedSpec& seed : spec.seeds) {
    const fs::path source = SharedPath(seed.file);
    motion::Clip clip = motion::ImportClip(source, seed.import, model.model());
    clip.metadata["source"] = source.filename().string();
    clip.metadata["task"] = seed.task;
    const fs::path target = seeds_dir / (seed.name + ".npz");
    motion::WriteClipNpz(clip, target);
    const motion::ClipStats stats = motion::ComputeClipStats(clip, &limits);
    const feasibility::FeasibilityReport feasible =
        feasibility::ScoreClip(clip, model, feasibility::FeasibilityOptions{}, target.string());
    WriteJson(seeds_dir.parent_path() / "report" / ("feasibility_" + seed.name + ".json"),
              feasible.ToJson(/*per_frame=*/false));
    int violations = 0;
    for (const auto& j : stats.joints) violations += j.violation_frames > 0 ? 1 : 0;
    json item = {{"name", seed.name},
                 {"task", seed.task},
                 {"file", target.string()},
                 {"frames", stats.frames},
                 {"fps", stats.fps},
                 {"duration_s", stats.duration},
                 {"root_displacement_xy_m", stats.root.displacement_xy},
                 {"joints_outside_limits", violations},
                 {"infeasible_fraction", feasible.summary.InfeasibleFraction()},
                 {"zmp_outside_fraction", feasible.summary.ZmpOutsideFraction()}};
    if (stats.object) {
      item["object_displacement_xy_m"] = stats.object->displacement_xy;
      item["object_max_z_m"] = stats.object->max_z;
    }
    spdlog::info(
        "seed {}: {} frames, {:.2f} s, root moved {:.2f} m{}, ZMP outside the support in "
        "{:.0f} % of frames -> {}",
        seed.name, stats.frames, stats.duration, stats.root.displacement_xy,
        stats.object ? fmt::format(", box moved {:.2f} m", stats.object->displacement_xy)
                     : std::string(),
        100 * feasible.summary.ZmpOutsideFraction(), target.string());
    out.push_back(item);
  }
  return out;
}

// The authored seed sets: made on first use (a task whose manifest seeds/<task>_seeds.json exists
// is reused), then checked (report/seeds_check.json). Each joins the evaluated seeds.
json AuthorSeeds(RunSpec& spec, const robot::RobotModel& model, const fs::path& seeds_dir) {
  json out = json::array();
  if (spec.authored_tasks.empty()) return out;
  const seeds::SeedOptions options =
      seeds::SeedOptions::Load(ConfigPath(spec.seeds_config).string());
  json checks = json::array();
  const seeds::SeedThresholds limits;
  for (const std::string& task_name : spec.authored_tasks) {
    const auto task = tasks::LoadTask(task_name);
    const seeds::SeedSet set = seeds::EnsureDefaultSeedSet(task_name, options, seeds_dir);
    const std::vector<fs::path>& files = set.files;
    spdlog::info("seeds: {} seed set {} ({} clips)", task_name, set.reused ? "reused" : "authored",
                 files.size());
    for (const fs::path& f : files) {
      const motion::Clip clip = motion::ReadClip(f);
      const seeds::SeedCheck check = seeds::CheckSeedClip(clip, *task, model, f.string());
      const std::string failures = check.Failures(limits);
      if (!failures.empty()) spdlog::warn("seeds: {} exceeds: {}", f.string(), failures);
      checks.push_back(check.ToJson(limits));
      SeedSpec seed;
      seed.name = f.stem().string();
      seed.file = f.string();
      seed.task = task_name;
      if (auto it = spec.authored_tracker_options.find(task_name);
          it != spec.authored_tracker_options.end()) {
        seed.tracker_options = it->second;
      }
      spec.seeds.push_back(seed);
      out.push_back({{"name", seed.name},
                     {"task", task_name},
                     {"file", f.string()},
                     {"frames", clip.frames()},
                     {"duration_s", clip.duration()},
                     {"checks_passed", failures.empty()},
                     {"failures", failures}});
    }
  }
  WriteJson(seeds_dir.parent_path() / "report" / "seeds_check.json", checks);
  return out;
}

json EvaluateSeeds(const RunSpec& spec, const robot::RobotModel& model, const fs::path& run_dir) {
  json out = json::array();
  const fitness::FitnessFunction fit(
      fitness::FitnessOptions::Load(ConfigPath(spec.fitness_config).string()));
  fs::create_directories(run_dir / "rollouts");
  for (const SeedSpec& seed : spec.seeds) {
    const motion::Clip reference = motion::ReadClip(run_dir / "seeds" / (seed.name + ".npz"));
    const auto task = tasks::LoadTask(seed.task);
    const auto tracker = tracking::MakeTracker(spec.tracker, *task, seed.tracker_options);
    tracking::EvalOptions options;
    options.progress = true;
    const tracking::EvalReport report =
        tracking::EvaluateReference(*task, *tracker, reference, fit, options);
    const fs::path rollout = run_dir / "rollouts" / (seed.name + ".npz");
    motion::WriteClipNpz(report.rollout.rollout, rollout);
    json j = report.ToJson();
    j["seed"] = seed.name;
    j["rollout_file"] = rollout.string();
    WriteJson(run_dir / "report" / ("eval_" + seed.name + ".json"), j);
    render::RenderOptions picture;
    picture.progress = false;
    picture.sheet_frames = 4;
    render::RenderToFile(model, {{&reference, "reference"}, {&report.rollout.rollout, "rollout"}},
                         run_dir / "report" / ("eval_" + seed.name + ".png"), picture);
    spdlog::info("eval {} ({}, {}): fitness {:.4g}, tracked {:.2f} of {:.2f} s{}", seed.name,
                 seed.task, spec.tracker, report.fitness.fitness, report.rollout.tracked_duration,
                 reference.duration(),
                 report.rollout.reason.empty() ? "" : " (" + report.rollout.reason + ")");
    out.push_back({{"seed", seed.name},
                   {"fitness", report.fitness.fitness},
                   {"product", report.fitness.product},
                   {"elite", report.fitness.elite},
                   {"completed", report.rollout.completed},
                   {"tracked_duration_s", report.rollout.tracked_duration},
                   {"reason", report.rollout.reason}});
  }
  return out;
}

json RunServices(const RunSpec& spec, const fs::path& report) {
  dds::ParticipantOptions participant;
  participant.domain_id = spec.domain;
  participant.profile = spec.profile;
  participant.name = "dart run " + spec.name;
  dds::ServiceRunner runner(participant);
  // The services that exist so far; the pipeline's own services replace these stand-ins as
  // later issues land (docs/architecture.md).
  dds::ServiceOptions worker{.id = spec.name + "/evaluator-0", .kind = "echo"};
  dds::ServiceOptions dispatcher{.id = spec.name + "/dispatcher", .kind = "probe"};
  demo::ProbeOptions probe;
  probe.target = worker.id;
  runner.Add(std::make_unique<demo::EchoService>(worker));
  runner.Add(std::make_unique<demo::ProbeService>(dispatcher, probe));
  runner.Start();
  monitor::MonitorOptions monitor_options;
  monitor_options.domain_id = spec.domain;
  monitor_options.profile = spec.profile;
  monitor::GraphMonitor monitor(monitor_options);
  std::this_thread::sleep_for(std::chrono::duration<double>(spec.discovery_s));
  const monitor::GraphSnapshot snapshot = monitor.Snapshot();
  runner.Stop();
  const json graph = monitor::ToJson(snapshot);
  WriteJson(report / "dds_graph.json", graph);
  spdlog::info("dds: domain {}, {} services, {} participants, {} topics (report/dds_graph.json)",
               spec.domain, snapshot.services.size(), snapshot.participants.size(),
               snapshot.topics.size());
  return {{"domain", spec.domain},
          {"profile", spec.profile},
          {"services", snapshot.services.size()},
          {"topics", snapshot.topics.size()}};
}

}  // namespace

void AddSeedsEvaluateCommand(CLI::App& seeds) {
  auto* cmd = seeds.add_subcommand(
      "evaluate", "Import, author, check and evaluate the seeds of every task (a run folder)");
  struct Args {
    std::string config;
    std::vector<std::string> overrides;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("-c,--config", args->config,
                  "Seed evaluation YAML (default configs/pipeline/seeds.yaml)");
  cmd->add_option("--set", args->overrides, "Override a key, e.g. --set run.name=test")->take_all();
  AddDiscoveryServerOption(cmd);
  cmd->callback([args] {
    const auto start = std::chrono::steady_clock::now();
    const std::string file =
        args->config.empty() ? ConfigPath("pipeline/seeds.yaml").string() : args->config;
    Config cfg = Config::Load(file);
    for (const auto& o : args->overrides) cfg.ApplyOverride(o);
    RunSpec spec = ReadSpec(cfg);

    const fs::path run_dir = spec.dir / spec.name;
    const fs::path report = run_dir / "report";
    for (const char* sub : {"seeds", "rollouts", "report", "logs", "checkpoints"}) {
      fs::create_directories(run_dir / sub);
    }
    SetupLogging(spdlog::level::to_string_view(spdlog::get_level()).data(),
                 (run_dir / "logs" / "run.log").string());
    spdlog::info("{}: run '{}' in {} (config {})", BuildDescription(), spec.name, run_dir.string(),
                 file);

    const robot::RobotModel model = robot::RobotModel::Load(ConfigPath(spec.model).string());
    json metrics = {{"run", spec.name}, {"config", file}, {"build", BuildDescription()}};
    metrics["robot"] = CheckRobot(spec, model, report);
    metrics["seeds"] = ImportSeeds(spec, model, run_dir / "seeds");
    metrics["authored_seeds"] = AuthorSeeds(spec, model, run_dir / "seeds");
    metrics["eval"] = EvaluateSeeds(spec, model, run_dir);
    metrics["dds"] = RunServices(spec, report);
    metrics["wall_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteJson(report / "metrics.json", metrics);
    fmt::print("run '{}' done in {:.1f} s: {} seeds imported, {} authored, report in {}\n",
               spec.name, metrics["wall_s"].get<double>(), metrics["seeds"].size(),
               metrics["authored_seeds"].size(), report.string());
  });
}

}  // namespace dart::cli
