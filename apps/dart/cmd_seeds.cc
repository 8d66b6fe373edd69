// dart seeds make --task T [--goal a,b ...] [--config F] -o DIR: the seed demonstrations of a
// task (docs/seeds.md), one .npz per goal (defaults: configs/seeds/default.yaml goals).
// dart seeds check DIR|CLIP... [--json]: the checks of seed clips (foot sliding, penetration,
// joint limits, hands on the box, box airborne without support, feasibility).
// dart seeds panel --task T [--distances ..] [--angles ..|--heights ..] [--config F]
// [--tracker-config Y] [-o DIR] [--json]: seeds made for a grid of goals across the seed range
// and each tracked in MuJoCo (KF -> DF): how robust a seed configuration is, beyond its defaults.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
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
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_check.h"
#include "dart/seeds/seed_maker.h"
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

// n values evenly spaced over [lo, hi], each 1% of the span inside it (goals on the seed range's
// boundary are rejected by rounding).
std::vector<double> Spread(double lo, double hi, int n) {
  const double m = 0.01 * (hi - lo);
  std::vector<double> v;
  v.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    v.push_back(n == 1 ? 0.5 * (lo + hi) : lo + m + (hi - lo - 2 * m) * i / (n - 1));
  }
  return v;
}

// The panel as a picture in the task's goal axes: each goal a ring (green: tracked to the end,
// filled when elite; red: fell; grey: an error), a line to the goal the rollout reached.
void WritePanelPng(const nlohmann::json& report, const tasks::Task& task,
                   const std::filesystem::path& path) {
  constexpr int kW = 760, kH = 760, kMargin = 70, kTop = 60;
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grey(170, 170, 170), green(60, 160, 40), red(40, 40, 210);
  double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
  auto extend = [&](const nlohmann::json& p) {
    lo_x = std::min(lo_x, p[0].get<double>());
    hi_x = std::max(hi_x, p[0].get<double>());
    lo_y = std::min(lo_y, p[1].get<double>());
    hi_y = std::max(hi_y, p[1].get<double>());
  };
  const std::optional<Eigen::Vector2d>& origin = task.spec().seed.origin;
  const nlohmann::json start =
      origin ? nlohmann::json::array({origin->x(), origin->y()}) : nlohmann::json();
  if (origin) extend(start);
  for (const auto& row : report["rows"]) {
    extend(row["goal"]);
    if (row.contains("achieved_goal")) extend(row["achieved_goal"]);
  }
  // One scale for both axes (a top view keeps its shape), with a margin.
  const double span = std::max({hi_x - lo_x, hi_y - lo_y, 0.2}) * 1.15;
  const double cx = 0.5 * (lo_x + hi_x), cy = 0.5 * (lo_y + hi_y);
  const int size = std::min(kW - 2 * kMargin, kH - kTop - kMargin);
  auto px = [&](const nlohmann::json& p) {
    return cv::Point(kMargin + static_cast<int>((p[0].get<double>() - cx) / span * size + size / 2),
                     kTop + static_cast<int>(size / 2 - (p[1].get<double>() - cy) / span * size));
  };
  cv::rectangle(img, {kMargin, kTop}, {kMargin + size, kTop + size}, black, 1);
  const auto& axes = task.spec().axes;
  const auto& s = report["summary"];
  cv::putText(
      img,
      fmt::format("seeds panel {}: {} of {} tracked to the end, {} within {} m, {} elite",
                  task.name(), s["completed"].get<int>(), s["goals"].get<int>(),
                  s["reached"].get<int>(), s["tolerance"].get<double>(), s["elite"].get<int>()),
      {kMargin, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1, cv::LINE_AA);
  cv::putText(img,
              fmt::format("{} ({}) {:.2f} .. {:.2f}", axes[0].name, axes[0].unit, cx - span / 2,
                          cx + span / 2),
              {kMargin, kTop + size + 25}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  cv::putText(img,
              fmt::format("{} ({}) {:.2f} .. {:.2f} (up)", axes[1].name, axes[1].unit,
                          cy - span / 2, cy + span / 2),
              {kMargin, kTop + size + 45}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  if (origin) {  // where the goal distances are measured from (the box's start for push, kick)
    cv::drawMarker(img, px(start), black, cv::MARKER_CROSS, 16, 2, cv::LINE_AA);
  }
  cv::putText(
      img,
      fmt::format("ring: goal (green: to the end, filled: elite; red: fell); dot: reached{}",
                  origin ? "; +: origin" : ""),
      {kMargin, kTop + size + 65}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  for (const auto& row : report["rows"]) {
    const cv::Point g = px(row["goal"]);
    if (row.contains("error")) {
      cv::circle(img, g, 9, grey, 2, cv::LINE_AA);
      continue;
    }
    const bool done = row["completed"].get<bool>();
    const cv::Scalar colour = done ? green : red;
    if (row.contains("achieved_goal")) {
      const cv::Point r = px(row["achieved_goal"]);
      cv::line(img, g, r, colour, 1, cv::LINE_AA);
      cv::circle(img, r, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    cv::circle(img, g, 9, colour, row["elite"].get<bool>() ? cv::FILLED : 2, cv::LINE_AA);
  }
  if (!cv::imwrite(path.string(), img)) Fail("cannot write the panel picture {}", path.string());
}

void RunPanel(const PanelArgs& a) {
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a.task);
  seeds::SeedOptions options = seeds::SeedOptions::Load(a.config);
  const tasks::SeedRange& range = task->spec().seed;
  // The grid, as the default goals of a copy of the options (the same conversion to the task's
  // goal axes as the defaults).
  std::vector<Eigen::Vector2d> grid;
  const seeds::SeedScript& script = seeds::FindSeedScript(a.task);
  if (script.goal_form == seeds::GoalForm::kHeightDistance) {
    if (!a.angles.empty()) {
      Fail("dart seeds panel: --angles is for push, kick and pick_place");
    }
    const std::vector<double> h =
        a.heights.empty() ? Spread(range.min[0], range.max[0], 3) : a.heights;
    const std::vector<double> d =
        a.distances.empty() ? Spread(range.min[1], range.max[1], 3) : a.distances;
    for (double x : h) {
      for (double y : d) {
        grid.emplace_back(x, y);
      }
    }
  } else {
    if (!a.heights.empty()) {
      Fail("dart seeds panel: --heights is for the hand-off");
    }
    const std::vector<double> d =
        a.distances.empty() ? Spread(range.distance_min, range.distance_max, 6) : a.distances;
    const std::vector<double> ang = a.angles.empty() ? std::vector<double>{-25, 0, 25} : a.angles;
    for (double x : d) {
      for (double y : ang) {
        grid.emplace_back(x, y);
      }
    }
  }
  options.goals.by_task[a.task] = grid;
  const std::vector<Eigen::VectorXd> goals = seeds::DefaultSeedGoals(*task, options);
  for (const auto& g : goals) {  // every bad goal before work
    seeds::RequireSeedGoal(*task, g);
  }
  const std::unique_ptr<tracking::Tracker> tracker = TrackerFromFlags(a.tracker, a.tracker_config);
  const fitness::FitnessFunction fit = FitnessFromFlag(a.fitness_config);
  const robot::RobotModel robot = robot::RobotModel::Load();

  nlohmann::json rows = nlohmann::json::array();
  int made = 0, completed = 0, elite = 0, reached = 0;
  const bool polar = script.goal_form == seeds::GoalForm::kPolar;
  const Eigen::Vector2d origin = range.origin.value_or(Eigen::Vector2d::Zero());
  double fitness_sum = 0, duration_sum = 0, duration_min = 1e9, duration_max = 0;
  Progress progress(fmt::format("panel {}", a.task), static_cast<int64_t>(goals.size()),
                    !a.no_progress && !a.json);
  std::vector<seeds::Seed> kept;
  for (size_t i = 0; i < goals.size(); ++i) {
    std::vector<double> g(goals[i].data(), goals[i].data() + goals[i].size());
    nlohmann::json row = {{"goal", g}};
    try {
      seeds::Seed seed = seeds::MakeSeed(*task, goals[i], robot, options, static_cast<int>(i));
      const tracking::EvalReport r = tracking::EvaluateReference(*task, *tracker, seed.clip, fit);
      ++made;
      completed += r.rollout.completed ? 1 : 0;
      elite += r.fitness.elite ? 1 : 0;
      fitness_sum += r.fitness.fitness;
      const double duration = seed.clip.duration();
      duration_sum += duration;
      duration_min = std::min(duration_min, duration);
      duration_max = std::max(duration_max, duration);
      row["seed"] = seed.name;
      row["duration_s"] = duration;
      row["completed"] = r.rollout.completed;
      row["tracked_s"] = r.rollout.tracked_duration;
      row["reason"] = r.rollout.reason;
      row["fitness"] = r.fitness.fitness;
      row["elite"] = r.fitness.elite;
      if (r.errors.has_box) {
        row["box_final_error_m"] = r.errors.box_final_error;
      }
      if (r.achieved_goal.size() == goals[i].size()) {
        row["achieved_goal"] = std::vector<double>(r.achieved_goal.data(),
                                                   r.achieved_goal.data() + r.achieved_goal.size());
        const double error = (r.achieved_goal - goals[i]).norm();
        row["goal_error"] = error;
        const bool hit = r.rollout.completed && error <= a.tolerance;
        row["reached"] = hit;
        reached += hit ? 1 : 0;
        if (polar) {  // the distances from the seed origin, requested and achieved in physics
          row["requested_distance_m"] = (goals[i].head<2>() - origin).norm();
          row["achieved_distance_m"] = (r.achieved_goal.head<2>() - origin).norm();
        }
      }
      if (!a.output.empty()) {
        kept.push_back(std::move(seed));
      }
    } catch (const Error& e) {
      row["error"] = e.what();  // a goal that cannot be authored or evaluated: the panel goes on
    }
    rows.push_back(row);
    progress.Tick();
  }
  progress.Done();
  const int n = static_cast<int>(goals.size());
  nlohmann::json summary = {{"goals", n},
                            {"made", made},
                            {"completed", completed},
                            {"elite", elite},
                            {"reached", reached},
                            {"tolerance", a.tolerance},
                            {"mean_fitness", made > 0 ? fitness_sum / made : 0.0},
                            {"duration_min_s", made > 0 ? duration_min : 0.0},
                            {"duration_max_s", made > 0 ? duration_max : 0.0},
                            {"duration_mean_s", made > 0 ? duration_sum / made : 0.0}};
  const nlohmann::json report = {
      {"task", a.task},
      {"config", a.config.empty() ? "configs/seeds/default.yaml" : a.config},
      {"tracker", a.tracker},
      {"tracker_config", a.tracker_config},
      {"tau_f", fit.options().TauF(a.task)},
      {"rows", rows},
      {"summary", summary}};
  if (!a.output.empty()) {
    seeds::WriteSeeds(kept, a.output);
    std::ofstream(std::filesystem::path(a.output) / "panel.json") << report.dump(2) << "\n";
    WritePanelPng(report, *task, std::filesystem::path(a.output) / "panel.png");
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
      a.task, n, made, completed, reached, a.tolerance, elite, fit.options().TauF(a.task),
      summary["mean_fitness"].get<double>(), summary["duration_min_s"].get<double>(),
      summary["duration_max_s"].get<double>(), summary["duration_mean_s"].get<double>());
}

}  // namespace

void AddSeedsCommands(CLI::App& app) {
  auto* seeds =
      app.add_subcommand("seeds", "Seed demonstrations: make, check, panel and evaluate them");
  seeds->require_subcommand(1);
  AddSeedsEvaluateCommand(*seeds);

  auto make = std::make_shared<MakeArgs>();
  auto* m = seeds->add_subcommand("make", "Author the seed clips of a task (IK + filter)");
  m->add_option("--task", make->task, "push | kick | handoff | pick_place")->required();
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
  p->add_option("--task", panel->task, "push | kick | handoff | pick_place")->required();
  p->add_option("--distances", panel->distances,
                "Goal distances from the seed origin, m (hand-off: presenting distances; "
                "default: 6 across the seed range, 3 for the hand-off)")
      ->delimiter(',')
      ->check(Between(0, 20, "m"));
  p->add_option("--angles", panel->angles,
                "Goal angles, deg (push, kick, pick_place; default -25,0,25)")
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
