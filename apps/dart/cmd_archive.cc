// dart archive show RUN_DIR [--json]: what the run's archive holds (counts per task, source,
// generation and zone; coverage; best fitness; size per elite).
// dart archive export RUN_DIR -o DIR [--task T] [--reference]: every elite as an npz clip.
// dart archive add RUN_DIR CLIP... --task T [--evaluate]: clips as seeds: imported as
// dynamically feasible (the paper's DF branch: the clip is its own rollout), or with --evaluate
// tracked in MuJoCo, scored and kept when they pass the elite rule (the KF branch).
#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dart/archive/archive.h"
#include "dart/archive/clip_import.h"
#include "dart/archive/elite_rule.h"
#include "dart/archive/task_settings.h"
#include "dart/core/error.h"
#include "dart/curriculum/curriculum_options.h"
#include "dart/motion/clip_io.h"
#include "dart/report/archive_summary.h"
#include "dart/report/run_report.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"
#include "eval_flags.h"

namespace dart::cli {
namespace {

namespace fs = std::filesystem;

archive::Archive OpenExisting(const std::string& run_dir) {
  const fs::path file = report::ArchivePath(run_dir);
  if (!fs::exists(file)) Fail("{}: no archive ({} does not exist)", run_dir, file.string());
  return archive::Archive::Open(file);
}

struct AddArgs {
  std::string run_dir, task, tracker = "wbc", tracker_config, fitness_config, curriculum_config;
  std::vector<std::string> clips;
  bool evaluate = false, json = false;
};

std::string Goal(const std::vector<double>& g) {
  std::string out;
  for (double v : g) out += fmt::format("{}{:.3f}", out.empty() ? "" : ", ", v);
  return "(" + out + ")";
}

void RunAdd(const AddArgs& a) {
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a.task);
  const fitness::FitnessFunction fit = FitnessFromFlag(a.fitness_config);
  const double tau_f = fit.options().TauF(task->name());
  const curriculum::CurriculumOptions cur =
      a.curriculum_config.empty()
          ? curriculum::CurriculumOptions::LoadDefault(task->name())
          : curriculum::CurriculumOptions::Load(a.curriculum_config, task->name());
  fs::create_directories(a.run_dir);
  archive::Archive arc = archive::Archive::Open(report::ArchivePath(a.run_dir));
  const archive::TaskSettings settings = archive::TaskSettings::FromTask(*task, cur, tau_f);
  archive::StoreTaskSettings(arc, settings);
  const tasks::BinGrid grid = settings.Grid();

  std::unique_ptr<tracking::Tracker> tracker;
  if (a.evaluate) tracker = TrackerFromFlags(a.tracker, a.tracker_config, *task);
  nlohmann::json rows = nlohmann::json::array();
  int added = 0;
  for (const std::string& path : a.clips) {
    const motion::Clip clip = motion::ReadClip(path);
    archive::Entry entry;
    motion::Clip rollout;
    std::string why_not;
    nlohmann::json errors;  // how far the rollout was from the reference (--evaluate)
    if (!a.evaluate) {
      try {
        entry.result = archive::ImportedRecord(*task, clip);
      } catch (const Error& e) {
        Fail("{}: {}", path, e.what());
      }
      entry.source = archive::EliteSource::kImported;
      entry.rollout = &clip;  // its own rollout; no separate reference
    } else {
      const tracking::EvalReport r = tracking::EvaluateReference(*task, *tracker, clip, fit);
      archive::ResultRecord& rec = entry.result;
      rec.job_id = archive::ClipJobId("seed", task->name(), clip);
      rec.task = task->name();
      rec.tracker = r.tracker;
      archive::SetFitness(r.fitness, rec);
      rec.fell = r.rollout.fell;
      rec.fall_reason = r.rollout.fell ? r.rollout.reason : "";
      rec.tracked_s = r.rollout.tracked_duration;
      rec.clip_s = clip.duration();
      rec.wall_s = r.rollout.wall_s;
      rec.achieved_goal.assign(r.achieved_goal.data(),
                               r.achieved_goal.data() + r.achieved_goal.size());
      rec.requested_goal = archive::MetadataGoal(clip);
      if (rec.requested_goal.size() != static_cast<size_t>(task->dims())) {
        rec.requested_goal = rec.achieved_goal;
      }
      if (!r.achieved_goal_error.empty()) rec.error = r.achieved_goal_error;
      rollout = r.rollout.rollout;
      errors = r.errors.ToJson();
      entry.source = archive::EliteSource::kSeed;
      entry.rollout = &rollout;
      entry.reference = &clip;
    }
    why_not = archive::ApplyEliteRule(grid, tau_f, entry.result);
    const archive::InsertOutcome o = arc.Insert(entry);
    added += o.elite_id >= 0 ? 1 : 0;
    const archive::ResultRecord& rec = entry.result;
    nlohmann::json row = {
        {"clip", path},          {"job_id", rec.job_id}, {"achieved_goal", rec.achieved_goal},
        {"bin", rec.bin},        {"elite", rec.elite},   {"new", o.inserted},
        {"elite_id", o.elite_id}};
    if (rec.evaluated) {
      row["fitness"] = rec.fitness;
      row["terms"] = rec.terms;
      row["fell"] = rec.fell;
      row["tracking_errors"] = errors;
    }
    if (!why_not.empty()) row["not_elite"] = why_not;
    rows.push_back(row);
    if (!a.json) {
      fmt::print("{}: goal {}, {}{}{}\n", path, Goal(rec.achieved_goal),
                 rec.evaluated ? fmt::format("fitness {:.4g}, ", rec.fitness) : "",
                 rec.elite ? fmt::format("elite in bin {}", rec.bin) : "not elite: " + why_not,
                 o.inserted ? "" : " (already in the archive: unchanged)");
    }
  }
  if (a.json) {
    fmt::print("{}\n", nlohmann::json{{"archive", arc.path().string()}, {"clips", rows}}.dump(2));
  } else {
    fmt::print("{} new elites in {}\n", added, arc.path().string());
  }
}

}  // namespace

void AddArchiveCommands(CLI::App& app) {
  auto* group = app.add_subcommand("archive", "The run's elite archive: show, export, add");
  group->require_subcommand(1);

  auto show_dir = std::make_shared<std::string>();
  auto show_json = std::make_shared<bool>(false);
  auto* show = group->add_subcommand("show", "Counts, coverage, fitness and size of an archive");
  show->add_option("run_dir", *show_dir, "The run folder (holds archive.sqlite)")->required();
  show->add_flag("--json", *show_json, "Print one JSON object");
  show->callback([show_dir, show_json] {
    const archive::Archive arc = OpenExisting(*show_dir);
    const nlohmann::json s = report::SummariseArchive(arc);
    fmt::print("{}", *show_json ? s.dump(2) + "\n" : report::SummaryText(s));
  });

  struct ExportArgs {
    std::string run_dir, output, task;
    bool reference = false;
  };
  auto ex = std::make_shared<ExportArgs>();
  auto* exp = group->add_subcommand("export", "Write every elite as an npz clip");
  exp->add_option("run_dir", ex->run_dir, "The run folder (holds archive.sqlite)")->required();
  exp->add_option("-o,--output", ex->output, "Output folder")->required();
  exp->add_option("--task", ex->task, "Only this task's elites");
  exp->add_flag("--reference", ex->reference, "Also write each elite's reference clip");
  exp->callback([ex] {
    const archive::Archive arc = OpenExisting(ex->run_dir);
    const robot::RobotModel robot = robot::RobotModel::Load();
    const auto written = archive::ExportElites(arc, archive::EliteFilter::Task(ex->task),
                                               ex->output, ex->reference, robot.model());
    fmt::print("{} elites written to {}\n", written.size(), ex->output);
  });

  auto add = std::make_shared<AddArgs>();
  auto* ad = group->add_subcommand(
      "add", "Add clips as seeds: imported as dynamically feasible, or --evaluate in MuJoCo");
  ad->add_option("run_dir", add->run_dir, "The run folder (archive.sqlite is made if absent)")
      ->required();
  ad->add_option("clips", add->clips, "Clip files (.npz, .csv)")->required();
  ad->add_option("--task", add->task, "push | kick | handoff | pick_place | none")->required();
  ad->add_flag("--evaluate", add->evaluate,
               "Track each clip in MuJoCo and keep it when it passes the elite rule (KF seeds)");
  ad->add_option("--tracker", add->tracker, "Tracker for --evaluate")->capture_default_str();
  ad->add_option("--tracker-config", add->tracker_config, "Tracker options YAML (--evaluate)");
  ad->add_option("--fitness-config", add->fitness_config,
                 "Fitness YAML with tau_f (default configs/fitness/default.yaml)");
  ad->add_option(
      "--curriculum-config", add->curriculum_config,
      "Curriculum YAML recorded with the task (default configs/curriculum/default.yaml)");
  ad->add_flag("--json", add->json, "Print one JSON object");
  ad->callback([add] { RunAdd(*add); });
}

}  // namespace dart::cli
