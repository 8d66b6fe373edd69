// dart eval CLIP [--task T] --tracker NAME [-o rollout.npz] [--json]: tracks a reference in MuJoCo
// (in its task's scene: --task auto, the default, takes the clip's metadata task) with one tracker,
// scores it with the fitness product (every term reported) and reports the goal the rollout
// reached.
#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_checks.h"
#include "clip_files.h"
#include "commands.h"
#include "dart/archive/clip_import.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/fitness/fitness_function.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/object_metadata.h"
#include "dart/render/eval_figure.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/tracker.h"
#include "eval_flags.h"

namespace dart::cli {
namespace {

struct EvalArgs {
  std::string clip, task = "auto", tracker = "wbc", output, fitness_config, tracker_config, picture;
  std::vector<double> box_size;
  std::optional<double> box_mass, box_friction;
  int start_frame = 0, max_frames = 0;
  bool json = false, no_progress = false;
};

std::string Text(const tracking::EvalReport& r) {
  const fitness::FitnessResult& f = r.fitness;
  std::string out = fmt::format("task {}, tracker {}: ", r.task, r.tracker);
  out += r.rollout.completed
             ? fmt::format("tracked all {:.2f} s\n", r.rollout.tracked_duration)
             : fmt::format("tracked {:.2f} of {:.2f} s: {}\n", r.rollout.tracked_duration,
                           (r.rollout.reference_frames - 1) / f.fps, r.rollout.reason);
  if (r.box) {
    out +=
        fmt::format("box {:.3f} x {:.3f} x {:.3f} m, {:.2f} kg, friction {:.2f}\n", r.box->size.x(),
                    r.box->size.y(), r.box->size.z(), r.box->mass, r.box->friction);
  }
  out += fmt::format("fitness {:.4g} (gate {}{}; product {:.4g})\n", f.fitness, f.gate,
                     f.gate_reason.empty() ? "" : ": " + f.gate_reason, f.product);
  const auto values = f.TermValues();
  for (size_t i = 0; i < values.size(); ++i) {
    out += fmt::format("  R_{:<9} {:.4f}\n", fitness::kTermNames[i], values[i]);
  }
  if (r.achieved_goal.size() > 0) {
    out += "achieved goal:";
    for (int i = 0; i < r.achieved_goal.size(); ++i)
      out += fmt::format(" {:.3f}", r.achieved_goal[i]);
    out += "\n";
  } else if (!r.achieved_goal_error.empty()) {
    out += "achieved goal: " + r.achieved_goal_error + "\n";
  }
  const tracking::TrackingErrors& e = r.errors;
  out += fmt::format(
      "errors: pelvis {:.3f} m mean / {:.3f} max, joints {:.3f} rad / {:.3f}, hands "
      "{:.3f} m / {:.3f}\n",
      e.pelvis_mean, e.pelvis_max, e.joint_mean, e.joint_max, e.hand_mean, e.hand_max);
  if (e.has_box) {
    out += fmt::format(
        "box: {:.3f} m mean / {:.3f} max error, lifted {:.3f} m, final ({:.3f}, {:.3f}, {:.3f}) vs "
        "reference ({:.3f}, {:.3f}, {:.3f}): {:.3f} m\n",
        e.box_mean, e.box_max, e.box_max_lift, e.box_final.x(), e.box_final.y(), e.box_final.z(),
        e.box_reference_final.x(), e.box_reference_final.y(), e.box_reference_final.z(),
        e.box_final_error);
  }
  out += fmt::format("wall time {:.2f} s for {:.2f} simulated s\n", r.rollout.wall_s,
                     r.rollout.tracked_duration);
  return out;
}

// The requested goal: the clip's metadata goal when it has one of the task's size, else what the
// reference itself achieves.
void WritePicture(const tasks::Task& task, const std::string& clip_path,
                  const motion::Clip& reference, const tracking::EvalReport& report,
                  const std::string& path) {
  render::EvalFigure f;
  f.reference = &reference;
  f.rollout = &report.rollout.rollout;
  const std::vector<double> meta = archive::MetadataGoal(reference);
  if (static_cast<int>(meta.size()) == task.dims()) {
    f.requested_goal = Eigen::Map<const Eigen::VectorXd>(meta.data(), task.dims());
  } else if (task.has_box() && reference.has_object()) {
    f.requested_goal = task.AchievedGoal(reference);
  }
  f.reached_goal = report.achieved_goal;
  f.fell = report.rollout.fell;
  f.title =
      fmt::format("{} ({}, {}): tracked {:.2f} of {:.2f} s, fitness {:.4g}",
                  std::filesystem::path(clip_path).filename().string(), report.task, report.tracker,
                  report.rollout.tracked_duration, reference.duration(), report.fitness.fitness);
  render::WriteEvalFigure(f, task, path);
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval", "Track a reference in MuJoCo with a tracker and score it (fitness terms, goal)");
  auto a = std::make_shared<EvalArgs>();
  cmd->add_option("clip", a->clip, "Reference clip (.npz at 50 fps; see dart import)")->required();
  cmd->add_option("--task", a->task,
                  "Task: push, kick, handoff, pick_place, none, or auto (the clip's metadata "
                  "'task'; none when it has none)")
      ->capture_default_str();
  std::string names;
  for (const std::string& n : tracking::TrackerNames()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--tracker", a->tracker, "Tracker: " + names + " (docs/control.md)")
      ->capture_default_str();
  cmd->add_option("--tracker-config", a->tracker_config,
                  "YAML with the tracker's options (configs/trackers/wbc.yaml lists the defaults)");
  cmd->add_option("--fitness-config", a->fitness_config,
                  "Fitness YAML (default configs/fitness/default.yaml)");
  cmd->add_option("-o,--output", a->output, "Write the rollout clip (.npz)");
  cmd->add_option("--picture", a->picture,
                  "Write a top view (.png): the box's path in the reference and in physics, the "
                  "requested goal and the goal reached");
  cmd->add_option("--box-size", a->box_size, "Box size x y z (m), overrides task and clip")
      ->expected(3)
      ->check(Between(motion::kMinObjectSize, motion::kMaxObjectSize, "m"));
  cmd->add_option("--box-mass", a->box_mass, "Box mass (kg), overrides task and clip")
      ->check(Between(motion::kMinObjectMass, motion::kMaxObjectMass, "kg"));
  cmd->add_option("--box-friction", a->box_friction, "Box friction, overrides task and clip")
      ->check(Between(motion::kMinObjectFriction, motion::kMaxObjectFriction));
  cmd->add_option("--start-frame", a->start_frame, "First reference frame to track")
      ->check(Between(0, motion::kMaxClipFrames));
  cmd->add_option("--max-frames", a->max_frames, "Track at most this many frames (0: all)")
      ->check(Between(0, motion::kMaxClipFrames));
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->add_flag("--no-progress", a->no_progress, "No progress bar");
  cmd->callback([a] {
    if (!a->picture.empty() && std::filesystem::path(a->picture).extension() != ".png") {
      Fail("--picture {}: a .png file is expected", a->picture);
    }
    const motion::Clip reference = motion::ReadClip(a->clip);
    const std::unique_ptr<tasks::Task> task = tasks::LoadTask(ClipTask(a->task, reference));
    std::unique_ptr<tracking::Tracker> tracker =
        TrackerFromFlags(a->tracker, a->tracker_config, *task);
    const fitness::FitnessFunction fit = FitnessFromFlag(a->fitness_config);
    tracking::EvalOptions options;
    options.rollout.start_frame = a->start_frame;
    options.rollout.max_frames = a->max_frames;
    if (!a->box_size.empty()) {
      options.box.size = Eigen::Vector3d(a->box_size[0], a->box_size[1], a->box_size[2]);
    }
    options.box.mass = a->box_mass;
    options.box.friction = a->box_friction;
    options.progress = !a->no_progress && !a->json;
    const tracking::EvalReport report =
        tracking::EvaluateReference(*task, *tracker, reference, fit, options);
    if (!a->output.empty()) motion::WriteClipNpz(report.rollout.rollout, a->output);
    if (!a->picture.empty()) WritePicture(*task, a->clip, reference, report, a->picture);
    if (a->json) {
      nlohmann::json j = report.ToJson();
      j["clip"] = a->clip;
      if (!a->output.empty()) j["output"] = a->output;
      if (!a->picture.empty()) j["picture"] = a->picture;
      fmt::print("{}\n", j.dump(2));
    } else {
      fmt::print("{}", Text(report));
      if (!a->output.empty()) fmt::print("rollout written to {}\n", a->output);
      if (!a->picture.empty()) fmt::print("picture written to {}\n", a->picture);
    }
  });
}

}  // namespace dart::cli
