// dart seeds make --task T [--goal a,b ...] [--config F] -o DIR: the seed demonstrations of a
// task (docs/seeds.md), one .npz per goal (defaults: configs/seeds/default.yaml goals).
// dart seeds check DIR|CLIP... [--json]: the checks of seed clips (foot sliding, penetration,
// joint limits, hands on the box, box airborne without support, feasibility).
// dart seeds panel --task T [--distances ..] [--angles ..|--heights ..] [--config F]
// [--tracker-config Y] [-o DIR] [--json]: seeds made for a grid of goals across the seed range
// and each tracked in MuJoCo (KF -> DF): how robust a seed configuration is, beyond its defaults.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/core/progress.h"
#include "dart/fitness/fitness_function.h"
#include "dart/motion/clip_io.h"
#include "dart/render/panel_figure.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_check.h"
#include "dart/seeds/seed_maker.h"
#include "dart/seeds/seed_panel.h"
#include "dart/seeds/seed_scripts.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/tracker.h"
#include "eval_flags.h"
#include "seeds_evaluate.h"

namespace dart::cli {
namespace {

struct MakeArgs {
  std::string task, config, output;
  std::vector<std::string> goals;
  bool json = false;
};

struct PanelArgs {
  std::string task, config, tracker = "wbc", tracker_config, fitness_config, output;
  std::vector<double> distances, angles, heights;
  double tolerance = 0.2;  // m: a goal counts as reached within this of the achieved goal
  bool json = false, no_progress = false;
};

struct CheckArgs {
  std::vector<std::string> paths;
  std::string task;
  bool json = false;
};

void RunMake(const MakeArgs& a) {
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a.task);
  const seeds::SeedOptions options = seeds::SeedOptions::Load(a.config);
  std::vector<Eigen::VectorXd> goals;
  for (const auto& g : a.goals) goals.push_back(task->ParseGoal(g, "--goal"));
  const robot::RobotModel robot = robot::RobotModel::Load();
  const std::vector<seeds::Seed> made = seeds::MakeSeeds(*task, goals, robot, options);
  const auto paths = seeds::WriteSeeds(made, a.output);
  nlohmann::json j = nlohmann::json::array();
  for (size_t i = 0; i < made.size(); ++i) {
    const seeds::Seed& s = made[i];
    std::vector<double> g(s.goal.data(), s.goal.data() + s.goal.size());
    std::vector<double> ach(s.achieved.data(), s.achieved.data() + s.achieved.size());
    j.push_back({{"file", paths[i].string()},
                 {"task", s.task},
                 {"goal", g},
                 {"achieved_goal", ach},
                 {"frames", s.clip.frames()},
                 {"duration_s", s.clip.duration()},
                 {"wall_s", s.wall_s}});
    if (!a.json) {
      fmt::print("{}: goal ({:.3f}) achieved ({:.3f}), {} frames ({:.2f} s), made in {:.1f} s\n",
                 paths[i].string(), fmt::join(g, ", "), fmt::join(ach, ", "), s.clip.frames(),
                 s.clip.duration(), s.wall_s);
    }
  }
  if (a.json) fmt::print("{}\n", j.dump(2));
}

void RunCheck(const CheckArgs& a) {
  std::vector<std::filesystem::path> files;
  for (const auto& p : a.paths) {
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> in_dir;
      for (const auto& e : std::filesystem::directory_iterator(p)) {
        if (e.path().extension() == ".npz") in_dir.push_back(e.path());
      }
      std::sort(in_dir.begin(), in_dir.end());
      if (in_dir.empty()) Fail("{}: no .npz clips in this directory", p);
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else {
      files.emplace_back(p);
    }
  }
  const robot::RobotModel robot = robot::RobotModel::Load();
  const seeds::SeedThresholds limits;
  nlohmann::json j = nlohmann::json::array();
  bool all_ok = true;
  if (!a.json) {
    fmt::print("{:<28} {:>6} {:>9} {:>9} {:>6} {:>9} {:>6} {:>9} {:>9} {:>9}  {}\n", "clip",
               "frames", "slide_m", "pen_m", "jlim", "hand_m", "air", "zmp_out", "res_N", "res_Nm",
               "status");
  }
  for (const auto& f : files) {
    const motion::Clip clip = motion::ReadClipNpz(f);
    std::string task_name = a.task;
    if (task_name.empty()) {
      const auto it = clip.metadata.find("task");
      if (it == clip.metadata.end()) {
        Fail("{}: the clip's metadata has no task; pass --task", f.string());
      }
      task_name = it->second;
    }
    const std::unique_ptr<tasks::Task> task = tasks::LoadTask(task_name);
    const seeds::SeedCheck c = seeds::CheckSeedClip(clip, *task, robot, f.string());
    const std::string failures = c.Failures(limits);
    all_ok = all_ok && failures.empty();
    j.push_back(c.ToJson(limits));
    if (!a.json) {
      const double zmp =
          std::isfinite(c.feasibility.max_zmp_outside) ? c.feasibility.max_zmp_outside : -1.0;
      fmt::print(
          "{:<28} {:>6} {:>9.4f} {:>9.4f} {:>6} {:>9.4f} {:>6} {:>9.4f} {:>9.2f} {:>9.2f}  {}\n",
          f.filename().string(), c.frames, c.foot_sliding, c.penetration, c.joint_limit_violations,
          c.hand_box_distance, c.box_airborne_unsupported, zmp, c.feasibility.max_residual_force,
          c.feasibility.max_residual_moment, failures.empty() ? "ok" : failures);
    }
  }
  if (a.json) fmt::print("{}\n", j.dump(2));
  if (!all_ok) Fail("dart seeds check: some clips exceed the seed thresholds");
}

void RunPanel(const PanelArgs& a) {
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a.task);
  const seeds::SeedOptions options = seeds::SeedOptions::Load(a.config);
  const std::vector<Eigen::Vector2d> grid =
      seeds::PanelGrid(*task, {a.distances, a.angles, a.heights});
  const std::unique_ptr<tracking::Tracker> tracker = TrackerFromFlags(a.tracker, a.tracker_config, *task);
  const fitness::FitnessFunction fit = FitnessFromFlag(a.fitness_config);
  const robot::RobotModel robot = robot::RobotModel::Load();
  Progress progress(fmt::format("panel {}", a.task), static_cast<int64_t>(grid.size()),
                    !a.no_progress && !a.json);
  seeds::SeedPanel panel = seeds::RunSeedPanel(*task, options, grid, *tracker, fit, robot,
                                               {a.tolerance, !a.output.empty()}, &progress);
  progress.Done();
  nlohmann::json& report = panel.report;
  report["config"] = a.config.empty() ? "configs/seeds/default.yaml" : a.config;
  report["tracker"] = a.tracker;
  report["tracker_config"] = a.tracker_config;
  const nlohmann::json& rows = report["rows"];
  const nlohmann::json& summary = report["summary"];
  const int n = summary["goals"].get<int>();
  const bool polar = seeds::FindSeedScript(a.task).goal_form == seeds::GoalForm::kPolar;
  if (!a.output.empty()) {
    seeds::WriteSeeds(panel.seeds, a.output);
    std::ofstream(std::filesystem::path(a.output) / "panel.json") << report.dump(2) << "\n";
    render::WritePanelFigure(report, *task, std::filesystem::path(a.output) / "panel.png");
  }
  if (a.json) {
    fmt::print("{}\n", report.dump(2));
    return;
  }
  fmt::print("{:<18} {:>8} {:>10} {:>8} {:>6} {:>9} {:>9} {:>13}  {}\n", "goal", "clip_s",
             "tracked_s", "fitness", "elite", "box_err", "goal_err", polar ? "dist req/ach" : "",
             "outcome");
  for (const auto& row : rows) {
    const std::vector<double> g = row["goal"];
    const std::string goal = fmt::format("{:.3f}", fmt::join(g, ","));
    if (row.contains("error")) {
      fmt::print("{:<18} error: {}\n", goal, row["error"].get<std::string>());
      continue;
    }
    const auto num = [&](const char* key) {
      return row.contains(key) ? fmt::format("{:.3f}", row[key].get<double>()) : std::string("-");
    };
    const std::string distances =
        row.contains("achieved_distance_m")
            ? fmt::format("{:.2f}/{:.2f}", row["requested_distance_m"].get<double>(),
                          row["achieved_distance_m"].get<double>())
            : "";
    fmt::print("{:<18} {:>8.2f} {:>10.2f} {:>8.3f} {:>6} {:>9} {:>9} {:>13}  {}\n", goal,
               row["duration_s"].get<double>(), row["tracked_s"].get<double>(),
               row["fitness"].get<double>(), row["elite"].get<bool>() ? "yes" : "no",
               num("box_final_error_m"), num("goal_error"), distances,
               row["completed"].get<bool>() ? "to the end" : row["reason"].get<std::string>());
  }
  fmt::print(
      "{}: {} goals, {} made, {} tracked to the end, {} reached (to the end and within {} m of "
      "the goal), {} elite (fitness >= {}), mean fitness {:.3f}, clips {:.2f}-{:.2f} s (mean "
      "{:.2f})\n",
      a.task, n, summary["made"].get<int>(), summary["completed"].get<int>(),
      summary["reached"].get<int>(), a.tolerance, summary["elite"].get<int>(),
      fit.options().TauF(a.task), summary["mean_fitness"].get<double>(),
      summary["duration_min_s"].get<double>(), summary["duration_max_s"].get<double>(),
      summary["duration_mean_s"].get<double>());
}

// The tasks with seed scripts, from the registry (push | kick | handoff | pick_place).
std::string SeedTasksHelp() { return fmt::format("{}", fmt::join(seeds::SeedTaskNames(), " | ")); }

// The tasks whose goals are a distance and an angle (push, kick, pick_place).
std::string PolarTasks() {
  std::vector<std::string> names;
  for (const seeds::SeedScript& s : seeds::SeedScriptRegistry()) {
    if (s.goal_form == seeds::GoalForm::kPolar) names.push_back(s.task);
  }
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

void AddSeedsCommands(CLI::App& app) {
  auto* seeds =
      app.add_subcommand("seeds", "Seed demonstrations: make, check, panel and evaluate them");
  seeds->require_subcommand(1);
  AddSeedsEvaluateCommand(*seeds);

  auto make = std::make_shared<MakeArgs>();
  auto* m = seeds->add_subcommand("make", "Author the seed clips of a task (IK + filter)");
  m->add_option("--task", make->task, SeedTasksHelp())->required();
  m->add_option("--goal", make->goals,
                "A goal in the task's axes, comma-separated (repeat; default: the default goals)");
  m->add_option("--config", make->config, "Seed options (default configs/seeds/default.yaml)");
  m->add_option("-o,--output", make->output, "Output directory")->required();
  m->add_flag("--json", make->json, "Print the seeds as JSON");
  m->callback([make] { RunMake(*make); });

  auto check = std::make_shared<CheckArgs>();
  auto* c = seeds->add_subcommand("check", "Check seed clips (kinematics and feasibility)");
  c->add_option("paths", check->paths, "Directories of .npz clips or clip files")->required();
  c->add_option("--task", check->task, "Task of the clips (default: the clip's metadata)");
  c->add_flag("--json", check->json, "Print the checks as JSON");
  c->callback([check] { RunCheck(*check); });

  auto panel = std::make_shared<PanelArgs>();
  auto* p = seeds->add_subcommand(
      "panel", "Make seeds for a grid of goals over the seed range and track each (KF -> DF)");
  p->add_option("--task", panel->task, SeedTasksHelp())->required();
  p->add_option("--distances", panel->distances,
                "Goal distances from the seed origin, m (hand-off: presenting distances; "
                "default: 6 across the seed range, 3 for the hand-off)")
      ->delimiter(',')
      ->check(Between(0, 20, "m"));
  p->add_option("--angles", panel->angles,
                fmt::format("Goal angles, deg ({}; default -25,0,25)", PolarTasks()))
      ->delimiter(',')
      ->check(Between(-180, 180, "deg"));
  p->add_option("--heights", panel->heights,
                "Hand-off goal heights, m (default: 3 across the seed range)")
      ->delimiter(',')
      ->check(Between(0, 3, "m"));
  p->add_option("--tolerance", panel->tolerance,
                "A goal counts as reached when tracked to the end with the achieved goal this "
                "close (task units, m)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  p->add_option("--config", panel->config, "Seed options (default configs/seeds/default.yaml)");
  p->add_option("--tracker", panel->tracker, "Tracker (docs/control.md)");
  p->add_option("--tracker-config", panel->tracker_config,
                "YAML with the tracker's options (dart run uses hand_forces: measured for pushes)");
  p->add_option("--fitness-config", panel->fitness_config,
                "Fitness YAML (default configs/fitness/default.yaml)");
  p->add_option("-o,--output", panel->output,
                "Write the seed clips, panel.json and panel.png (the goal grid, coloured) here");
  p->add_flag("--json", panel->json, "Print the panel as JSON");
  p->add_flag("--no-progress", panel->no_progress, "No progress bar");
  p->callback([panel] { RunPanel(*panel); });
}

}  // namespace dart::cli
