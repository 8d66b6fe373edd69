// dart seeds make --task T [--goal a,b ...] [--config F] -o DIR: the seed demonstrations of a
// task (docs/seeds.md), one .npz per goal (defaults: configs/seeds/default.yaml goals).
// dart seeds check DIR|CLIP... [--json]: the checks of seed clips (foot sliding, penetration,
// joint limits, hands on the box, box airborne without support, feasibility).
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_check.h"
#include "dart/seeds/seed_maker.h"
#include "dart/tasks/task_registry.h"

namespace dart::cli {
namespace {

struct MakeArgs {
  std::string task, config, output;
  std::vector<std::string> goals;
  bool json = false;
};

struct CheckArgs {
  std::vector<std::string> paths;
  std::string task;
  bool json = false;
};

Eigen::VectorXd ParseGoal(const std::string& text, int dims) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      Fail("--goal '{}': expected {} comma-separated numbers", text, dims);
    }
  }
  if (static_cast<int>(v.size()) != dims) {
    Fail("--goal '{}': expected {} comma-separated numbers, got {}", text, dims, v.size());
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), dims);
}

void RunMake(const MakeArgs& a) {
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a.task);
  const seeds::SeedOptions options = seeds::SeedOptions::Load(a.config);
  std::vector<Eigen::VectorXd> goals;
  for (const auto& g : a.goals) goals.push_back(ParseGoal(g, task->dims()));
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

}  // namespace

void AddSeedsCommands(CLI::App& app) {
  auto* seeds = app.add_subcommand("seeds", "Seed demonstrations: make and check them");
  seeds->require_subcommand(1);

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
}

}  // namespace dart::cli
