// dart tracker train | export: the tracking policy's training (issue 21; stage 1, DAgger from
// `wbc`, common/policy_train) and its ONNX export for the robot (common/policy_export). A thin
// front: reads the clips and the options, prints a line per round, saves the checkpoint after
// every round (docs/policy.md).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "clip_files.h"
#include "commands.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/motion/clip_io.h"
#include "dart/policy/mlp_policy.h"
#include "dart/policy_export/onnx_export.h"
#include "dart/policy_train/dagger.h"
#include "dart/robot/robot_model.h"
#include "dart/sim/scene.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"

namespace dart::cli {
namespace {

namespace fs = std::filesystem;

void AddTrain(CLI::App& group) {
  struct Args {
    std::string clips, task = "auto", output, config, resume, stage = "dagger";
    std::vector<std::string> overrides;
    int rounds = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = group.add_subcommand(
      "train", "Train the tracking policy on clips (stage dagger: DAgger from wbc)");
  cmd->add_option("--clips", a->clips, "Folder of .npz/.csv clips (or one clip)")->required();
  cmd->add_option("--task", a->task,
                  "Task of every clip (its box in the scene, its tracker options for the "
                  "teacher); auto: each clip's own (its metadata 'task'; none when it has none)")
      ->capture_default_str();
  cmd->add_option("-o,--output", a->output, "Policy checkpoint to write (.npz), after every round")
      ->required();
  cmd->add_option("--config", a->config, "Training options (default configs/policy/dagger.yaml)");
  cmd->add_option("--set", a->overrides, "Override a key, e.g. --set episodes=32")->take_all();
  cmd->add_option("--rounds", a->rounds, "DAgger rounds (overrides the config's)")
      ->check(Between(1, 100000));
  cmd->add_option("--resume", a->resume, "Continue from this policy checkpoint")
      ->check(CLI::ExistingFile);
  cmd->add_option("--stage", a->stage, "Training stage: dagger (ppo comes later)")
      ->check(CLI::IsMember({"dagger"}))
      ->capture_default_str();
  cmd->callback([a] {
    Config cfg =
        Config::Load(a->config.empty() ? ConfigPath("policy/dagger.yaml").string() : a->config);
    for (const auto& o : a->overrides) cfg.ApplyOverride(o);
    policy_train::DaggerOptions options = policy_train::DaggerOptions::FromConfig(cfg);
    if (a->rounds > 0) options.rounds = a->rounds;
    std::map<std::string, std::shared_ptr<const tasks::Task>> tasks_by_name;
    auto task_named = [&](const std::string& name) {
      auto& t = tasks_by_name[name];
      if (!t) t = tasks::LoadTask(name);
      return t;
    };
    std::vector<policy_train::TrainingClip> clips;
    std::map<std::string, int> per_task;
    for (const fs::path& f : ClipFiles(a->clips)) {
      policy_train::TrainingClip c;
      c.name = f.filename().string();
      c.clip = motion::ReadClip(f);
      const std::string name = ClipTask(a->task, c.clip);
      try {
        c.task = task_named(name);
      } catch (const Error& e) {
        Fail("{}: {}", f.string(), e.what());
      }
      c.scene = tracking::TaskSceneOptions(*c.task, c.clip);
      ++per_task[name];
      clips.push_back(std::move(c));
    }
    policy::MlpPolicy policy =
        a->resume.empty()
            ? policy::MlpPolicy::Init(options.observation, options.hidden,
                                      sim::Scene(clips.front().scene).joints(), options.seed)
            : policy::MlpPolicy::Load(a->resume);
    std::string counts;
    for (const auto& [name, n] : per_task)
      counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, name);
    fmt::print(
        "dart tracker train: {} clip(s) ({}), {} round(s) of {} episodes, observation {} ({}), "
        "teacher {}\n",
        clips.size(), counts, options.rounds, options.episodes,
        policy::ToString(policy.observation_set()), policy.observation_size(), options.teacher);
    const fs::path log = fs::path(a->output).replace_extension(".csv");
    std::ofstream csv(log, a->resume.empty() ? std::ios::trunc : std::ios::app);
    if (a->resume.empty()) csv << "round,beta,samples,loss,episodes,to_end,mean_tracked_s,wall_s\n";
    policy_train::TrainDagger(
        policy, clips, options,
        [&](const policy_train::DaggerRound& r, const policy::MlpPolicy& p) {
          p.Save(a->output);
          csv << fmt::format("{},{:.4f},{},{:.6f},{},{},{:.3f},{:.2f}\n", r.round, r.beta,
                             r.samples, r.loss, r.episodes, r.to_end, r.mean_tracked_s, r.wall_s)
              << std::flush;
          fmt::print(
              "round {:>3}: beta {:.3f}, {} samples, loss {:.4f}, {}/{} episodes to the end, "
              "{:.2f} s tracked on average, {:.1f} s\n",
              r.round, r.beta, r.samples, r.loss, r.to_end, r.episodes, r.mean_tracked_s, r.wall_s);
          std::fflush(stdout);
        });
    fmt::print("wrote {} and {}\n", a->output, log.string());
  });
}

void AddExport(CLI::App& group) {
  struct Args {
    std::string checkpoint, output, clip;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = group.add_subcommand(
      "export", "Write a policy checkpoint as ONNX (opset 11) for the robot, BeyondMimic's layout");
  cmd->add_option("checkpoint", a->checkpoint, "Policy checkpoint (.npz of dart tracker train)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "ONNX file to write")->required();
  cmd->add_option("--clip", a->clip,
                  "Embed this reference (50 fps): inputs obs and time_step, outputs the actions "
                  "and the reference at that step, as BeyondMimic's exporter writes")
      ->check(CLI::ExistingFile);
  cmd->callback([a] {
    const policy::MlpPolicy policy = policy::MlpPolicy::Load(a->checkpoint);
    policy_export::OnnxExportOptions options;
    options.run_path = fs::absolute(a->checkpoint).string();
    std::optional<motion::Clip> clip;
    std::optional<robot::RobotModel> robot;
    if (!a->clip.empty()) {
      clip = motion::ReadClip(a->clip);
      robot = robot::RobotModel::Load();
      options.reference = &*clip;
      options.model = robot->model();
    }
    policy_export::ExportOnnx(policy, a->output, options);
    const policy_export::OnnxInfo info = policy_export::ReadOnnx(a->output);
    fmt::print(
        "wrote {} ({} bytes): opset {}, inputs {}, outputs {}; observation {} ({}), "
        "stage {} ({} iterations){}\n",
        a->output, fs::file_size(a->output), info.opset, fmt::join(info.inputs, ", "),
        fmt::join(info.outputs, ", "), policy::ToString(policy.observation_set()),
        policy.observation_size(), policy.stage, policy.iterations,
        clip ? fmt::format("; reference {} ({} frames)", a->clip, clip->frames()) : "");
  });
}

}  // namespace

void AddTrackerCommands(CLI::App& app) {
  CLI::App* group = app.add_subcommand("tracker", "The tracking policy: train, export");
  group->require_subcommand(1);
  AddTrain(*group);
  AddExport(*group);
}

}  // namespace dart::cli
