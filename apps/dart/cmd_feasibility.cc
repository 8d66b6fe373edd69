// dart feasibility CLIP: a cheap, deterministic physical-feasibility score of a kinematic
// reference (docs/feasibility.md): required external wrench, what the stance feet cannot supply,
// ZMP outside the support, torque excess, foot sliding and penetration. A table for people,
// JSON (--json) for scripts.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/feasibility/clip_feasibility.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"

namespace dart::cli {
namespace {

constexpr double kMaxSeconds = motion::kMaxClipFrames / motion::kMinFps;

struct FeasibilityArgs {
  std::string clip;
  std::string task;
  std::string model;
  bool json = false;
  bool per_frame = false;
  double csv_fps = 30.0;
  double start = 0.0;
  double end = -1.0;
  feasibility::FeasibilityOptions options;
};

void RunFeasibility(const FeasibilityArgs& a) {
  feasibility::FeasibilityOptions options = a.options;
  if (!a.task.empty()) {
    const auto task = tasks::LoadTask(a.task);
    options.hand_distance = task->spec().contact_rule.distance;
    options.airborne_margin = task->spec().contact_rule.airborne_margin;
    if (task->spec().box) {
      options.box_size = task->spec().box->size;
      options.box_mass = task->spec().box->mass;
    }
  }
  motion::Clip clip = motion::ReadClip(a.clip, a.csv_fps);
  if (a.start > 0 || a.end >= 0) {
    const int first = static_cast<int>(std::lround(a.start * clip.fps));
    const int last = a.end >= 0 ? static_cast<int>(std::lround(a.end * clip.fps)) : clip.frames();
    if (first < 0 || last > clip.frames() || first + 2 > last) {
      Fail("{}: --start {} --end {} select frames [{}, {}) of {}; need at least 2", a.clip, a.start,
           a.end, first, last, clip.frames());
    }
    clip = motion::SliceFrames(clip, first, last);
  }
  const robot::RobotModel robot =
      a.model.empty() ? robot::RobotModel::Load() : robot::RobotModel::Load(a.model);
  const auto t0 = std::chrono::steady_clock::now();
  const feasibility::FeasibilityReport report =
      feasibility::ScoreClip(clip, robot, options, a.clip);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (a.json) {
    fmt::print("{}\n", report.ToJson(a.per_frame).dump(2));
    return;
  }
  fmt::print("{}", report.ToTable(a.per_frame));
  fmt::print("  scored in {:.3f} s ({:.0f} frames/s)\n", seconds,
             seconds > 0 ? report.summary.frames / seconds : 0.0);
}

}  // namespace

void AddFeasibilityCommand(CLI::App& app) {
  auto args = std::make_shared<FeasibilityArgs>();
  auto* cmd = app.add_subcommand(
      "feasibility", "Score the physical feasibility of a reference clip (no simulation)");
  cmd->add_option("clip", args->clip, "Clip file (.npz or LAFAN1 .csv)")->required();
  cmd->add_flag("--json", args->json, "Print JSON");
  cmd->add_flag("--per-frame", args->per_frame, "Add per-frame values (table rows / JSON arrays)");
  cmd->add_option("--task", args->task,
                  "Task whose box (when the clip's metadata has none) and contact rule apply");
  cmd->add_option("--model", args->model, "Robot MJCF (default configs/robots/g1_29dof.xml)");
  cmd->add_option("--csv-fps", args->csv_fps, "Frame rate of a .csv clip")
      ->capture_default_str()
      ->check(Between(motion::kMinFps, motion::kMaxFps, "fps"));
  cmd->add_option("--start", args->start, "First second of the clip to score")
      ->check(Between(0, kMaxSeconds, "s"));
  cmd->add_option("--end", args->end, "Score up to this second (exclusive)")
      ->check(Between(0, kMaxSeconds, "s"));
  feasibility::FeasibilityOptions& o = args->options;
  cmd->add_option("--mu", o.pyramid.mu, "Foot friction coefficient")
      ->capture_default_str()
      ->check(Between(0.01, 10));
  cmd->add_option("--pyramid-edges", o.pyramid.edges, "Edges of each friction pyramid")
      ->capture_default_str()
      ->check(Between(3, 64));
  cmd->add_option("--stance-height", o.stance_height, "Stance: lowest sole corner below (m)")
      ->capture_default_str()
      ->check(Between(0, 1, "m"));
  cmd->add_option("--stance-speed", o.stance_speed, "Stance: corner slower than (m/s)")
      ->capture_default_str()
      ->check(Between(0, 10, "m/s"));
  cmd->add_option("--window", o.acceleration_window, "Acceleration smoothing window (s)")
      ->capture_default_str()
      ->check(Between(0, 10, "s"));
  cmd->add_option("--max-residual-force", o.max_residual_force, "Infeasible above (N)")
      ->capture_default_str()
      ->check(Between(0, 1e6, "N"));
  cmd->add_option("--max-residual-moment", o.max_residual_moment, "Infeasible above (N m)")
      ->capture_default_str()
      ->check(Between(0, 1e6, "N m"));
  cmd->add_option("--max-zmp-outside", o.max_zmp_outside, "Infeasible above (m)")
      ->capture_default_str()
      ->check(Between(0, 10, "m"));
  cmd->callback([args] { RunFeasibility(*args); });
}

}  // namespace dart::cli
