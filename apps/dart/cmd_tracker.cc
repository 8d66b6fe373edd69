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
#include "dart/policy_train/ppo.h"
#include "dart/robot/robot_model.h"
#include "dart/sim/scene.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"

namespace dart::cli {
namespace {

namespace fs = std::filesystem;

struct TrainArgs {
  std::string clips, task = "auto", output, config, ppo_config, resume, stage = "dagger";
  std::vector<std::string> overrides;
  int rounds = 0, iterations = 0;
};

// The clips of --clips, each with its task (--task, or its metadata's) and scene.
std::vector<policy_train::TrainingClip> TrainingClips(const TrainArgs& a) {
  std::map<std::string, std::shared_ptr<const tasks::Task>> tasks_by_name;
  std::vector<policy_train::TrainingClip> clips;
  std::map<std::string, int> per_task;
  for (const fs::path& f : ClipFiles(a.clips)) {
    motion::Clip clip = motion::ReadClip(f);
    const std::string name = ClipTask(a.task, clip);
    auto& t = tasks_by_name[name];
    try {
      if (!t) t = tasks::LoadTask(name);
    } catch (const Error& e) {
      Fail("{}: {}", f.string(), e.what());
    }
    ++per_task[name];
    clips.push_back(policy_train::TaskTrainingClip(f.filename().string(), std::move(clip), t));
  }
  std::string counts;
  for (const auto& [name, n] : per_task) {
    counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, name);
  }
  fmt::print("dart tracker train: {} clip(s) ({})\n", clips.size(), counts);
  return clips;
}

// A stage's options file with the --set overrides meant for it: "ppo.KEY=V" for PPO, the rest
// for DAgger (with --stage ppo alone a bare KEY=V goes to PPO too).
Config StageConfig(const TrainArgs& a, const std::string& stage) {
  const std::string& file = stage == "ppo" ? a.ppo_config : a.config;
  Config cfg = Config::Load(file.empty() ? ConfigPath("policy/" + stage + ".yaml").string() : file);
  for (const std::string& o : a.overrides) {
    const bool for_ppo = o.rfind("ppo.", 0) == 0;
    if (stage == "ppo" && for_ppo) cfg.ApplyOverride(o.substr(4));
    if (stage == "ppo" && !for_ppo && a.stage == "ppo") cfg.ApplyOverride(o);
    if (stage == "dagger" && !for_ppo && a.stage != "ppo") cfg.ApplyOverride(o);
  }
  return cfg;
}

void RunDaggerStage(const TrainArgs& a, policy::MlpPolicy& policy,
                    const std::vector<policy_train::TrainingClip>& clips,
                    const policy_train::DaggerOptions& options, bool append) {
  fmt::print("dagger: {} round(s) of {} episodes, observation {} ({}), teacher {}\n",
             options.rounds, options.episodes, policy::ToString(policy.observation_set()),
             policy.observation_size(), options.teacher);
  const fs::path log = fs::path(a.output).replace_extension(".csv");
  // A resumed run written to a new output starts its own CSV, with the header.
  append = append && fs::exists(log) && fs::file_size(log) > 0;
  std::ofstream csv(log, append ? std::ios::app : std::ios::trunc);
  if (!append) {
    csv << "round,beta,samples,loss,episodes,to_end,mean_tracked_s,wall_s,start_concentration\n";
  }
  policy_train::TrainDagger(
      policy, clips, options, [&](const policy_train::DaggerRound& r, const policy::MlpPolicy& p) {
        p.Save(a.output);
        csv << fmt::format("{},{:.4f},{},{:.6f},{},{},{:.3f},{:.2f},{:.3f}\n", r.round, r.beta,
                           r.samples, r.loss, r.episodes, r.to_end, r.mean_tracked_s, r.wall_s,
                           r.start_concentration)
            << std::flush;
        fmt::print(
            "round {:>3}: beta {:.3f}, {} samples, loss {:.4f}, {}/{} episodes to the end, "
            "{:.2f} s tracked on average, {:.1f} s{}\n",
            r.round, r.beta, r.samples, r.loss, r.to_end, r.episodes, r.mean_tracked_s, r.wall_s,
            options.start.adaptive
                ? fmt::format("; starts x{:.1f} where it fell", r.start_concentration)
                : "");
        std::fflush(stdout);
      });
  fmt::print("wrote {} and {}\n", a.output, log.string());
}

void RunPpoStage(const TrainArgs& a, policy::MlpPolicy& policy,
                 const std::vector<policy_train::TrainingClip>& clips,
                 const policy_train::PpoOptions& options) {
  // The critic and the action noise beside the checkpoint: a resumed run continues with them.
  const fs::path state = fs::path(a.output).replace_extension(".ppo.pt");
  const fs::path log = fs::path(a.output).replace_extension(".ppo.csv");
  const bool append = !a.resume.empty() && fs::exists(state) && fs::exists(log);
  fmt::print(
      "ppo: {} iteration(s) of {} envs x {} steps (the critic alone for the first {}), "
      "critic {} inputs, state {}{}\n",
      options.iterations, options.envs, options.steps, options.critic_pretrain_iterations,
      policy_train::CriticObservationSize(), state.string(), fs::exists(state) ? " (resumed)" : "");
  std::ofstream csv(log, append ? std::ios::app : std::ios::trunc);
  if (!append) {
    csv << "iteration,critic_only,mean_reward,mean_return,mean_episode_s,episodes,falls,"
           "value_loss,surrogate,entropy,kl,lr,std,physics_s,network_s,update_s,wall_s,"
           "start_concentration,anchor\n";
  }
  policy_train::TrainPpo(
      policy, clips, options, state,
      [&](const policy_train::PpoIteration& r, const policy::MlpPolicy& p) {
        p.Save(a.output);
        csv << fmt::format(
                   "{},{},{:.6f},{:.5f},{:.3f},{},{},{:.6f},{:.6f},{:.4f},{:.6f},{:.2e},{:.4f},"
                   "{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.6f}\n",
                   r.iteration, r.critic_only ? 1 : 0, r.mean_reward, r.mean_return,
                   r.mean_episode_s, r.episodes, r.falls, r.value_loss, r.surrogate, r.entropy,
                   r.kl, r.lr, r.std, r.physics_s, r.network_s, r.update_s, r.wall_s,
                   r.start_concentration, r.anchor)
            << std::flush;
        fmt::print(
            "iteration {:>4}{}: reward/step {:.4f}, return {:.3f} over {} episodes ({} falls, "
            "{:.2f} s), value loss {:.4f}, std {:.3f}; physics {:.1f} s, networks {:.1f} s, "
            "update {:.1f} s{}\n",
            r.iteration, r.critic_only ? " (critic)" : "", r.mean_reward, r.mean_return, r.episodes,
            r.falls, r.mean_episode_s, r.value_loss, r.std, r.physics_s, r.network_s, r.update_s,
            options.anchor_weight > 0 ? fmt::format(", anchor {:.5f}", r.anchor) : "");
        std::fflush(stdout);
      });
  fmt::print("wrote {}, {} and {}\n", a.output, state.string(), log.string());
}

void AddTrain(CLI::App& group) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* cmd = group.add_subcommand(
      "train",
      "Train the tracking policy on clips: dagger (from wbc), ppo (fine-tuning), or both in turn");
  cmd->add_option("--clips", a->clips, "Folder of .npz/.csv clips (or one clip)")->required();
  cmd->add_option("--task", a->task,
                  "Task of every clip (its box in the scene, its tracker options for the "
                  "teacher); auto: each clip's own (its metadata 'task'; none when it has none)")
      ->capture_default_str();
  cmd->add_option("-o,--output", a->output,
                  "Policy checkpoint to write (.npz), after every round or iteration")
      ->required();
  cmd->add_option("--config", a->config, "DAgger options (default configs/policy/dagger.yaml)");
  cmd->add_option("--ppo-config", a->ppo_config, "PPO options (default configs/policy/ppo.yaml)");
  cmd->add_option("--set", a->overrides,
                  "Override a key, e.g. --set episodes=32 (DAgger), --set ppo.envs=32 (PPO)")
      ->take_all();
  cmd->add_option("--rounds", a->rounds, "DAgger rounds (overrides the config's)")
      ->check(Between(1, 100000));
  cmd->add_option("--iterations", a->iterations, "PPO iterations (overrides the config's)")
      ->check(Between(1, 10000000));
  cmd->add_option("--resume", a->resume, "Continue from this policy checkpoint")
      ->check(CLI::ExistingFile);
  cmd->add_option("--stage", a->stage, "dagger, ppo (needs --resume: a policy to fine-tune), both")
      ->check(CLI::IsMember({"dagger", "ppo", "both"}))
      ->capture_default_str();
  cmd->callback([a] {
    if (a->stage == "ppo" && a->resume.empty()) {
      Fail("--stage ppo fine-tunes a policy: give it with --resume (or use --stage both)");
    }
    // Every option is read (and checked) before any work.
    const bool dagger = a->stage != "ppo", ppo = a->stage != "dagger";
    policy_train::DaggerOptions dagger_options =
        policy_train::DaggerOptions::FromConfig(StageConfig(*a, "dagger"));
    if (a->rounds > 0) dagger_options.rounds = a->rounds;
    policy_train::PpoOptions ppo_options;
    if (ppo) ppo_options = policy_train::PpoOptions::FromConfig(StageConfig(*a, "ppo"));
    if (a->iterations > 0) ppo_options.iterations = a->iterations;
    const std::vector<policy_train::TrainingClip> clips = TrainingClips(*a);
    policy::MlpPolicy policy =
        a->resume.empty()
            ? policy::MlpPolicy::Init(dagger_options.observation, dagger_options.hidden,
                                      sim::Scene(clips.front().scene).joints(), dagger_options.seed)
            : policy::MlpPolicy::Load(a->resume);
    if (dagger) RunDaggerStage(*a, policy, clips, dagger_options, !a->resume.empty());
    if (ppo) RunPpoStage(*a, policy, clips, ppo_options);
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
