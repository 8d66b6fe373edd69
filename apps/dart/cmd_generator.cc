// dart generator train --clips DIR --task T -o gen.pt: trains the goal-conditioned motion
// generator on clips (each labelled with the goal it achieves), with a progress bar and the loss
// curve as PNG. dart generate --ckpt gen.pt --task T --goal x,y [--n N] -o DIR: samples clips
// for a goal (npz, for dart render and dart eval). dart generator ablate: the paper's Table II
// protocol; dart generator attention: the cross-attention heatmap. docs/generator.md.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>

#include "cli_checks.h"
#include "clip_files.h"
#include "commands.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/core/progress.h"
#include "dart/fitness/fitness_options.h"
#include "dart/generator/ablation.h"
#include "dart/generator/allocator.h"
#include "dart/generator/generator.h"
#include "dart/generator_eval/protocol.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"

namespace dart::cli {
namespace {

namespace fs = std::filesystem;

std::string Vec(const Eigen::VectorXd& v) {
  std::string s;
  for (int i = 0; i < v.size(); ++i) s += fmt::format("{}{:.3f}", i ? ", " : "", v(i));
  return "(" + s + ")";
}

// Options from --config (or the default YAML) and --set overrides.
generator::GeneratorOptions ReadOptions(const std::string& config,
                                        const std::vector<std::string>& overrides) {
  Config cfg =
      Config::Load(config.empty() ? ConfigPath("generator/default.yaml").string() : config);
  for (const auto& o : overrides) cfg.ApplyOverride(o);
  return generator::GeneratorOptions::FromConfig(cfg);
}

std::vector<motion::Clip> ReadClips(const std::string& path) {
  std::vector<motion::Clip> clips;
  for (const fs::path& f : ClipFiles(path)) clips.push_back(motion::ReadClip(f));
  return clips;
}

void AddTrain(CLI::App& group) {
  struct Args {
    std::string clips, task, output, config, loss_png, model, resume;
    std::vector<std::string> overrides;
    int steps = -1;
    bool no_progress = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = group.add_subcommand("train", "Train the motion generator on clips of one task");
  cmd->add_option("--clips", a->clips, "Folder of .npz/.csv clips (or one clip)")->required();
  cmd->add_option("--task", a->task, "Task: push, kick, handoff, pick_place or none")->required();
  cmd->add_option("-o,--output", a->output, "Checkpoint to write (e.g. gen.pt)")->required();
  cmd->add_option("--config", a->config, "Generator YAML (default configs/generator/default.yaml)");
  cmd->add_option("--set", a->overrides, "Override a key, e.g. --set train.steps=500")->take_all();
  cmd->add_option("--steps", a->steps, "Training steps (overrides train.steps)")
      ->check(Between(0, 10'000'000));
  cmd->add_option("--resume", a->resume, "Continue training this checkpoint (its options)");
  cmd->add_option("--loss-png", a->loss_png, "Loss curve PNG (default: beside -o, .loss.png)");
  cmd->add_option("--model", a->model, "Robot MJCF (default configs/robots/g1_29dof.xml)");
  cmd->add_flag("--no-progress", a->no_progress, "No progress bar");
  cmd->callback([a] {
    generator::TuneMallocForTensors();  // before the first tensor
    const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a->task);
    const std::vector<motion::Clip> clips = ReadClips(a->clips);
    std::unique_ptr<generator::Generator> gen;
    if (!a->resume.empty()) {
      gen = std::make_unique<generator::Generator>(generator::Generator::Load(a->resume));
      if (gen->task_name() != task->name()) {
        Fail("--resume {} was trained for task {}, not {}", a->resume, gen->task_name(),
             task->name());
      }
      if (a->steps >= 0) gen->SetTrainSteps(a->steps);
    } else {
      generator::GeneratorOptions options = ReadOptions(a->config, a->overrides);
      if (a->steps >= 0) options.train.steps = a->steps;
      const robot::RobotModel model =
          a->model.empty() ? robot::RobotModel::Load() : robot::RobotModel::Load(a->model);
      gen = std::make_unique<generator::Generator>(
          options, motion::FrameFeatures::FromJointTable(model.joints(), task->has_box()), *task);
    }
    for (size_t i = 0; i < clips.size(); ++i) {
      fmt::print("clip {}: {} frames, goal {}\n", i, clips[i].frames(),
                 Vec(task->AchievedGoal(clips[i])));
    }
    const int steps = gen->options().train.steps;
    fmt::print("training {} ({}, {} parameters, {}) on {} clip{} for {} steps\n", task->name(),
               gen->options().model.architecture == generator::Architecture::kDual ? "dual-branch"
                                                                                   : "flat",
               gen->parameter_count(), gen->device(), clips.size(), clips.size() == 1 ? "" : "s",
               steps);
    Progress progress("train", steps, !a->no_progress);
    const generator::TrainReport report =
        gen->Train(clips, *task, [&](int, double) { progress.Tick(); });
    progress.Done();
    gen->Save(a->output);
    fs::path png = a->loss_png;
    if (png.empty()) png = fs::path(a->output).replace_extension(".loss.png");
    generator::WriteLossCurvePng(report, png, fmt::format("generator loss, task {}", task->name()));
    fmt::print("{} windows, loss {:.4g} -> {:.4g}, {:.1f} s ({:.0f} tokens/s)\n", report.windows,
               report.first_loss, report.last_loss, report.seconds,
               report.seconds > 0 ? static_cast<double>(report.tokens) / report.seconds : 0.0);
    fmt::print("wrote {} and {}\n", a->output, png.string());
  });
}

void AddAttention(CLI::App& group) {
  struct Args {
    std::string ckpt, clips, output;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = group.add_subcommand(
      "attention", "Local-to-global cross-attention heatmap (PNG) of a dual-branch generator");
  cmd->add_option("--ckpt", a->ckpt, "Generator checkpoint")->required();
  cmd->add_option("--clips", a->clips, "Clips whose windows are averaged over")->required();
  cmd->add_option("-o,--output", a->output, "Heatmap PNG")->required();
  cmd->callback([a] {
    generator::TuneMallocForTensors();  // before the first tensor
    const generator::Generator gen = generator::Generator::Load(a->ckpt);
    const std::unique_ptr<tasks::Task> task = tasks::LoadTask(gen.task_name());
    Eigen::MatrixXd sum;
    int windows = 0;
    for (const motion::Clip& clip : ReadClips(a->clips)) {
      const Eigen::VectorXd goal = task->AchievedGoal(clip);
      for (const motion::Window& w :
           motion::SegmentClip(clip, gen.codec(), gen.options().TrainWindows())) {
        const Eigen::MatrixXd att = gen.GroupCrossAttention(
            w.features, generator::WindowCondition(*task, goal, clip, w.anchor_frame,
                                                   gen.options().remaining_goal));
        sum = windows == 0 ? att : Eigen::MatrixXd(sum + att);
        ++windows;
      }
    }
    const Eigen::MatrixXd mean = sum / windows;
    const generator::TokenLayout tokens(gen.codec().layout(), 1);
    std::vector<std::string> rows, cols;
    for (int g : tokens.local_groups) rows.emplace_back(gen.codec().layout().groups()[g].name);
    for (int g : tokens.global_groups) cols.emplace_back(gen.codec().layout().groups()[g].name);
    generator::WriteAttentionPng(mean, rows, cols, a->output,
                                 fmt::format("cross-attention, {} windows, unmask_prob {}", windows,
                                             gen.options().diffusion.unmask_prob));
    for (int r = 0; r < mean.rows(); ++r) {
      std::string line = fmt::format("{:<12}", rows[r]);
      for (int c = 0; c < mean.cols(); ++c) line += fmt::format(" {}={:.3f}", cols[c], mean(r, c));
      fmt::print("{}\n", line);
    }
    fmt::print("wrote {}\n", a->output);
  });
}

// The flags `ablate` and `evaluate` share: the goal sets and how the clips are judged.
struct ProtocolFlags {
  std::string task, output, tracker_config, fitness_config, model, clips, span_clips;
  std::string goal_set = generator_eval::GoalSets().front().name;
  std::vector<std::string> overrides;
  int goals = 20, threads = 1;
  uint64_t seed = 1;
  std::optional<uint64_t> tune_seed;
  bool no_physics = false, no_quality = false, no_seeds = false, json = false;
};

void AddProtocolFlags(CLI::App& cmd, ProtocolFlags& f) {
  cmd.add_option("--task", f.task, "Task (with a box)")->required();
  cmd.add_option("--goals", f.goals, "Novel goals (drawn from the --goal-set region)")
      ->capture_default_str()
      ->check(Between(1, 100'000));
  std::string sets;
  for (const generator_eval::GoalSetEntry& e : generator_eval::GoalSets()) {
    sets += fmt::format("{}{}: {}", sets.empty() ? "" : "; ", e.name, e.description);
  }
  cmd.add_option("--goal-set", f.goal_set, "Where the novel goals lie (" + sets + ")")
      ->capture_default_str()
      ->check(CLI::IsMember(generator_eval::GoalSetNames()));
  cmd.add_option("--span-clips", f.span_clips,
                 "Clips whose goals span the seed_span goal set (default: --clips; e.g. the "
                 "kinematic seeds when the clips are their rollouts)");
  cmd.add_option("--seed", f.seed, "Seed of the reported goal set and its samples")
      ->capture_default_str();
  cmd.add_option("--tune-seed", f.tune_seed,
                 "Seed of a second goal set (the one tuned on), evaluated beside it");
  cmd.add_option("--tracker-config", f.tracker_config,
                 "YAML with the wbc tracker's options (default: configs/trackers/wbc.yaml's)");
  cmd.add_option("--fitness-config", f.fitness_config,
                 "Fitness YAML (default configs/fitness/default.yaml)");
  cmd.add_option("--threads", f.threads, "Threads for the rollouts and quality checks")
      ->capture_default_str()
      ->check(Between(1, 256));
  cmd.add_flag("--no-physics", f.no_physics, "Kinematic metrics only (no MuJoCo rollouts)");
  cmd.add_flag("--no-quality", f.no_quality, "Skip the kinematic quality checks");
  cmd.add_flag("--no-seeds", f.no_seeds, "Do not evaluate the training clips themselves");
  cmd.add_flag("--json", f.json, "Also print the protocol's JSON (it is always written)");
  cmd.add_option("--model", f.model, "Robot MJCF (default configs/robots/g1_29dof.xml)");
}

generator_eval::ProtocolOptions ToProtocolOptions(const ProtocolFlags& f, const tasks::Task& task) {
  generator_eval::ProtocolOptions o;
  if (!f.span_clips.empty())
    o.span_goals = generator_eval::SeedGoals(task, ReadClips(f.span_clips));
  o.goals = f.goals;
  o.goal_set = generator_eval::GoalSetFromName(f.goal_set);
  o.seed = f.seed;
  o.tune_seed = f.tune_seed;
  o.eval.physics = !f.no_physics;
  o.eval.quality = !f.no_quality;
  o.eval.tracker_config = f.tracker_config;
  o.eval.fitness = fitness::FitnessOptions::Load(
      f.fitness_config.empty() ? ConfigPath("fitness/default.yaml").string() : f.fitness_config);
  o.eval.threads = f.threads;
  o.evaluate_seeds = !f.no_seeds;
  o.output = f.output;
  return o;
}

// Progress on stderr, one line per stage and per finished variant on stdout.
generator_eval::ProtocolObserver PrintingObserver(std::unique_ptr<Progress>& bar) {
  generator_eval::ProtocolObserver obs;
  obs.on_train_step = [&bar](const std::string& variant, int step, int steps) {
    if (!bar) bar = std::make_unique<Progress>("train " + variant, steps);
    bar->Set(step);
    if (step == steps) {
      bar->Done();
      bar.reset();
    }
  };
  obs.on_stage = [](const std::string& variant, const std::string& what) {
    fmt::print("{}: {}\n", variant, what);
    std::fflush(stdout);
  };
  obs.on_variant = [](const generator_eval::VariantResult& v) {
    const generator_eval::EvalSummary& s = v.report.summary;
    fmt::print("{}: G.Err {:.3f} m, success {:.2f}, H-o {:.2f} m{}\n", v.name,
               s.kinematic.goal_error, s.kinematic.success, s.kinematic.hand_object,
               s.has_physics ? fmt::format(", tracked to the end {:.2f}, G.Err in physics {:.3f} m",
                                           s.tracked_share, s.physics_goal_error)
                             : "");
    std::fflush(stdout);
  };
  return obs;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) Fail("cannot write {}", path.string());
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

void WriteReports(const generator_eval::ProtocolResult& result, const fs::path& dir,
                  const std::string& stem, bool print_json) {
  fs::create_directories(dir);
  const nlohmann::json j = generator_eval::ProtocolJson(result);
  WriteText(dir / (stem + ".md"), generator_eval::ProtocolMarkdown(result));
  WriteText(dir / (stem + ".json"), j.dump(2) + "\n");
  for (const generator_eval::VariantResult& v : result.variants) {
    if (v.curve.empty()) continue;
    const fs::path png = dir / fmt::format("curve_{}.png", v.name);
    generator_eval::WriteCurvePng(
        v, png,
        fmt::format("{} on {} goals (seed {}): checkpoints along the training", v.name,
                    result.options.goals, result.options.seed));
    fmt::print("wrote {}\n", png.string());
  }
  if (print_json) fmt::print("{}\n", j.dump(2));
  fmt::print("wrote {} and {}\n", (dir / (stem + ".md")).string(),
             (dir / (stem + ".json")).string());
}

void AddAblate(CLI::App& group) {
  struct Args {
    ProtocolFlags f;
    std::string config;
    std::vector<std::string> variants;
    int steps = -1, eval_every = 0;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = group.add_subcommand(
      "ablate",
      "Table II: train dual, dual without unmasking and flat; score them on novel goals, "
      "kinematically and in physics");
  cmd->add_option("--clips", a->f.clips, "Training clips (the paper: the 4 base motions)")
      ->required();
  cmd->add_option("-o,--output", a->f.output,
                  "Folder: checkpoints, clips, ablation.md, ablation.json, curve PNG")
      ->required();
  cmd->add_option("--config", a->config, "Generator YAML (default configs/generator/default.yaml)");
  cmd->add_option("--set", a->f.overrides, "Override a key, e.g. --set train.steps=500")
      ->take_all();
  cmd->add_option("--steps", a->steps, "Training steps of each variant")
      ->check(Between(0, 10'000'000));
  cmd->add_option("--variants", a->variants, "Variants to run (default: dual dual_no_unmask flat)")
      ->delimiter(',');
  cmd->add_option("--eval-every", a->eval_every,
                  "Evaluate the dual variant every N training steps (the curve; 0: at the end)")
      ->capture_default_str()
      ->check(Between(0, 10'000'000));
  AddProtocolFlags(*cmd, a->f);
  cmd->callback([a] {
    generator::TuneMallocForTensors();  // before the first tensor
    const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a->f.task);
    if (!task->has_box()) Fail("--task {}: the ablation metrics need a box task", task->name());
    const std::vector<motion::Clip> clips = ReadClips(a->f.clips);
    const robot::RobotModel robot =
        a->f.model.empty() ? robot::RobotModel::Load() : robot::RobotModel::Load(a->f.model);
    generator::GeneratorOptions base = ReadOptions(a->config, a->f.overrides);
    if (a->steps >= 0) base.train.steps = a->steps;
    generator_eval::ProtocolOptions options = ToProtocolOptions(a->f, *task);
    if (!a->variants.empty()) options.variants = a->variants;

    options.eval_every = a->eval_every;
    std::unique_ptr<Progress> bar;
    const generator_eval::ProtocolResult result =
        generator_eval::RunProtocol(clips, *task, robot, base, options, PrintingObserver(bar));
    WriteReports(result, a->f.output, "ablation", a->f.json);
  });
}

void AddEvaluate(CLI::App& group) {
  struct Args {
    ProtocolFlags f;
    std::string ckpt, name;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = group.add_subcommand(
      "evaluate",
      "The Table II protocol on a trained checkpoint: novel goals, kinematic and in physics");
  cmd->add_option("--ckpt", a->ckpt, "Generator checkpoint (dart generator train or ablate)")
      ->required();
  cmd->add_option("--clips", a->f.clips,
                  "The seed clips: evaluated beside it, and their goals span the default goal "
                  "set (needed unless --goal-set seed_range)");
  cmd->add_option("-o,--output", a->f.output, "Folder: clips, evaluation.md, evaluation.json")
      ->required();
  cmd->add_option("--name", a->name, "Row name (default: the checkpoint's file name)");
  cmd->add_option("--set", a->f.overrides,
                  "Override a sampling key of the checkpoint (sample.*, diffusion.guidance, "
                  "diffusion.ddim_steps), e.g. --set sample.max_frames=600")
      ->take_all();
  AddProtocolFlags(*cmd, a->f);
  cmd->callback([a] {
    generator::TuneMallocForTensors();  // before the first tensor
    const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a->f.task);
    const robot::RobotModel robot =
        a->f.model.empty() ? robot::RobotModel::Load() : robot::RobotModel::Load(a->f.model);
    generator::Generator gen = generator::Generator::Load(a->ckpt);
    if (gen.task_name() != task->name()) {
      Fail("--ckpt {} was trained for task {}, not {}", a->ckpt, gen.task_name(), task->name());
    }
    if (!a->f.overrides.empty()) {
      Config cfg = Config::Parse(gen.options().ToYaml(), a->ckpt + " (options)");
      for (const auto& o : a->f.overrides) {
        if (!generator::Generator::IsSamplingOverride(o)) {
          Fail(
              "--set {}: only sample.*, diffusion.guidance, diffusion.ddim_steps and threads can "
              "change on a trained checkpoint",
              o);
        }
        cfg.ApplyOverride(o);
      }
      gen.SetSamplingOptions(generator::GeneratorOptions::FromConfig(cfg));
    }
    std::vector<motion::Clip> seeds;
    if (!a->f.clips.empty()) seeds = ReadClips(a->f.clips);
    const std::string name = a->name.empty() ? fs::path(a->ckpt).stem().string() : a->name;
    std::unique_ptr<Progress> bar;
    const generator_eval::ProtocolResult result = generator_eval::EvaluateTrained(
        gen, name, seeds, *task, robot, ToProtocolOptions(a->f, *task), PrintingObserver(bar));
    WriteReports(result, a->f.output, "evaluation", a->f.json);
  });
}

void AddGenerate(CLI::App& app) {
  struct Args {
    std::string ckpt, task, goal, output, start, model;
    int n = 1;
    int batch = 16;
    uint64_t seed = 0;
    std::optional<double> guidance;
    int max_frames = 0;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("generate", "Sample clips for a goal from a trained generator");
  cmd->add_option("--ckpt", a->ckpt, "Generator checkpoint (dart generator train)")->required();
  cmd->add_option("--task", a->task, "Task the generator was trained for")->required();
  cmd->add_option("--goal", a->goal, "Goal values, comma-separated (e.g. 1.0,-0.5)")->required();
  cmd->add_option("-o,--output", a->output, "Folder for the clips (gen_000.npz, ...)")->required();
  cmd->add_option("--n", a->n, "Number of clips")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--batch", a->batch, "Clips sampled together in one batched DDIM run")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the first clip (clip i uses seed + i)")
      ->capture_default_str();
  cmd->add_option("--guidance", a->guidance, "CFG weight (default: the checkpoint's)")
      ->check(Between(0, 100));
  cmd->add_option("--start", a->start,
                  "Start clip: its first frame (or its frames, if >= h) starts every clip "
                  "(default: the training clips' first frames in turn)");
  cmd->add_option("--max-frames", a->max_frames, "Length limit (default: the checkpoint's)")
      ->check(Between(1, motion::kMaxClipFrames));
  cmd->add_option("--model", a->model,
                  "Robot MJCF for the body poses (default configs/robots/g1_29dof.xml)");
  cmd->callback([a] {
    generator::TuneMallocForTensors();  // before the first tensor
    const robot::RobotModel robot =
        a->model.empty() ? robot::RobotModel::Load() : robot::RobotModel::Load(a->model);
    const std::unique_ptr<tasks::Task> task = tasks::LoadTask(a->task);
    generator::Generator gen = generator::Generator::Load(a->ckpt);
    if (gen.task_name() != task->name()) {
      Fail("--ckpt {} was trained for task {}, not {}", a->ckpt, gen.task_name(), task->name());
    }
    if (a->max_frames > 0) {
      generator::SampleOptions sample = gen.options().sample;
      sample.max_frames = a->max_frames;
      gen.SetSampleOptions(sample);
    }
    const Eigen::VectorXd goal = task->ParseGoal(a->goal, "--goal");
    std::vector<motion::Clip> starts;
    if (!a->start.empty()) {
      starts.push_back(motion::ReadClip(a->start));
    } else {
      starts = gen.start_frames();
      if (starts.empty()) Fail("--ckpt {} has no start frames; give --start", a->ckpt);
    }
    fs::create_directories(a->output);
    const std::optional<double> guidance = a->guidance;
    Progress progress("generate", a->n);
    for (int first = 0; first < a->n; first += a->batch) {
      const int count = std::min(a->batch, a->n - first);
      std::vector<Eigen::VectorXd> goals(static_cast<size_t>(count), goal);
      std::vector<motion::Clip> batch_starts;
      std::vector<uint64_t> seeds;
      for (int i = first; i < first + count; ++i) {
        batch_starts.push_back(starts[static_cast<size_t>(i) % starts.size()]);
        seeds.push_back(a->seed + static_cast<uint64_t>(i));
      }
      std::vector<motion::Clip> clips =
          gen.GenerateBatch(*task, goals, batch_starts, seeds, guidance);
      for (int j = 0; j < count; ++j) {
        motion::Clip& clip = clips[static_cast<size_t>(j)];
        generator::GroundGenerated(gen.options().sample, robot.model(), clip);
        motion::ComputeForwardKinematics(robot.model(), clip);  // body poses for dart eval
        const fs::path out = fs::path(a->output) / fmt::format("gen_{:03d}.npz", first + j);
        motion::WriteClipNpz(clip, out);
        progress.Tick();
        fmt::print("{}: {} frames ({:.2f} s), achieved goal {} for {}\n", out.string(),
                   clip.frames(), clip.duration(), Vec(task->AchievedGoal(clip)), Vec(goal));
      }
    }
    progress.Done();
  });
}

}  // namespace

void AddGeneratorCommands(CLI::App& app) {
  auto* group =
      app.add_subcommand("generator", "The motion generator: train, ablate, evaluate, attention");
  group->require_subcommand(1);
  AddTrain(*group);
  AddAblate(*group);
  AddEvaluate(*group);
  AddAttention(*group);
  AddGenerate(app);
}

}  // namespace dart::cli
