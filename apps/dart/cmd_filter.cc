// dart filter CLIP -o OUT.npz: the dynamics filter (docs/filter.md). Cleans the stance feet,
// moves the ZMP into the support polygon (preview control on the CoM + whole-body IK) and puts
// holding hands on the box; writes the corrected clip with its contact schedule and prints the
// feasibility before and after (a table, or JSON with --json).
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/filter/dynamics_filter.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/object_metadata.h"
#include "dart/motion/resample.h"
#include "dart/robot/robot_model.h"

namespace dart::cli {
namespace {

struct FilterArgs {
  std::string clip, output, config, model;
  bool json = false;
  std::vector<double> box_size;
  double csv_fps = 30.0, fps_out = 50.0;
  std::optional<double> start, end;
};

void PrintTable(const filter::FilterReport& r) {
  const feasibility::FeasibilitySummary &b = r.before, &a = r.after;
  fmt::print("{:<36} {:>12} {:>12}\n", "", "before", "after");
  auto row_i = [](const char* name, int x, int y) {
    fmt::print("{:<36} {:>12} {:>12}\n", name, x, y);
  };
  auto row_d = [](const char* name, double x, double y) {
    fmt::print("{:<36} {:>12.4f} {:>12.4f}\n", name, x, y);
  };
  row_i("frames", b.frames, a.frames);
  row_i("infeasible frames", b.infeasible_frames, a.infeasible_frames);
  row_i("flight frames", b.flight_frames, a.flight_frames);
  row_i("single / double support frames", b.single_support_frames, a.single_support_frames);
  row_i("  double support frames", b.double_support_frames, a.double_support_frames);
  row_i("ZMP outside frames", b.zmp_outside_frames, a.zmp_outside_frames);
  row_i("ZMP outside, single support", b.zmp_outside_single_support_frames,
        a.zmp_outside_single_support_frames);
  row_i("ZMP outside > margin", b.zmp_outside_margin_frames, a.zmp_outside_margin_frames);
  row_d("mean ZMP outside (m)", b.mean_zmp_outside, a.mean_zmp_outside);
  row_d("max ZMP outside (m)", b.max_zmp_outside, a.max_zmp_outside);
  row_d("mean residual force (N)", b.mean_residual_force, a.mean_residual_force);
  row_d("max residual force (N)", b.max_residual_force, a.max_residual_force);
  row_d("mean residual moment (N m)", b.mean_residual_moment, a.mean_residual_moment);
  row_d("max residual moment (N m)", b.max_residual_moment, a.max_residual_moment);
  row_d("max sliding (m/frame)", b.max_sliding, a.max_sliding);
  row_d("total sliding (m)", b.total_sliding, a.total_sliding);
  row_d("max penetration (m)", b.max_penetration, a.max_penetration);
  row_d("max torque excess (N m)", b.max_torque_excess, a.max_torque_excess);
  row_d("max joint acceleration (rad/s^2)", r.max_joint_acceleration_before,
        r.max_joint_acceleration_after);
  fmt::print("stance segments left {} right {} (frames {} / {}), hand holds {} / {} frames\n",
             r.left_stance_segments, r.right_stance_segments, r.left_stance_frames,
             r.right_stance_frames, r.left_hold_frames, r.right_hold_frames);
  fmt::print(
      "max foot correction {:.4f} m / {:.4f} rad, max CoM shift {:.4f} m, max hand correction "
      "{:.4f} m\n",
      r.max_foot_correction, r.max_foot_rotation, r.max_com_shift, r.max_hand_correction);
  fmt::print("max joint acceleration of the output: {} at frame {}\n",
             r.max_joint_acceleration_joint, r.max_joint_acceleration_frame);
  fmt::print("passes:");
  for (size_t i = 0; i < r.passes.size(); ++i) {
    fmt::print(" [{}] zmp-out {} ik-fail {} shift {:.3f}", i, r.passes[i].zmp_outside_frames,
               r.passes[i].ik_failed_frames, r.passes[i].max_com_shift);
  }
  fmt::print(
      "\nkept pass {} of {}, IK failed frames {} (max residual {:.4g}), CoM height {:.3f} "
      "m, {:.2f} s\n",
      r.best_iteration, r.iterations_run, r.ik_failed_frames, r.ik_max_residual, r.com_height,
      r.wall_s);
  if (!r.ik_failures.empty()) fmt::print("IK failures:\n{}", r.ik_failures);
}

void RunFilter(const FilterArgs& a) {
  const filter::FilterOptions options = filter::FilterOptions::FromConfig(
      Config::Load(a.config.empty() ? ConfigPath("filter/default.yaml").string() : a.config));
  std::optional<tasks::BoxSpec> box;
  if (!a.box_size.empty()) {
    if (a.box_size.size() != 3 || a.box_size[0] <= 0 || a.box_size[1] <= 0 || a.box_size[2] <= 0) {
      Fail("--box-size: expected three positive lengths x y z (m)");
    }
    box = tasks::BoxSpec{};
    box->size = Eigen::Vector3d(a.box_size[0], a.box_size[1], a.box_size[2]);
  }
  const robot::RobotModel robot =
      a.model.empty() ? robot::RobotModel::Load() : robot::RobotModel::Load(a.model);
  motion::ImportOptions io;
  io.fps_in = a.clip.ends_with(".csv") ? a.csv_fps : 0.0;
  io.fps_out = a.fps_out;
  io.start_s = a.start;
  io.end_s = a.end;
  const motion::Clip clip = motion::ImportClip(a.clip, io, robot.model());
  const filter::FilterResult result = filter::FilterReference(clip, robot, options, box);
  motion::WriteClipNpz(result.clip, a.output);
  if (a.json) {
    fmt::print("{}\n", result.report.ToJson().dump(2));
    return;
  }
  fmt::print("{}: {} frames at {} fps -> {}\n", a.clip, clip.frames(), clip.fps, a.output);
  PrintTable(result.report);
}

}  // namespace

void AddFilterCommand(CLI::App& app) {
  auto args = std::make_shared<FilterArgs>();
  auto* cmd = app.add_subcommand(
      "filter", "Correct a reference clip into a dynamically consistent one (dynamics filter)");
  cmd->add_option("clip", args->clip, "Clip file (.npz or LAFAN1 .csv)")->required();
  cmd->add_option("-o,--output", args->output, "Output clip (.npz)")->required();
  cmd->add_option("--config", args->config, "Filter options (default configs/filter/default.yaml)");
  cmd->add_flag("--json", args->json, "Print the report as JSON");
  cmd->add_option("--box-size", args->box_size, "Physical box size x y z (m) for the hands")
      ->expected(3)
      ->check(Between(motion::kMinObjectSize, motion::kMaxObjectSize, "m"));
  cmd->add_option("--model", args->model, "Robot MJCF (default configs/robots/g1_29dof.xml)");
  cmd->add_option("--csv-fps", args->csv_fps, "Frame rate of a .csv clip")
      ->capture_default_str()
      ->check(Between(motion::kMinFps, motion::kMaxFps, "fps"));
  cmd->add_option("--fps", args->fps_out, "Resample to this rate first")
      ->capture_default_str()
      ->check(Between(motion::kMinFps, motion::kMaxFps, "fps"));
  cmd->add_option("--start-s", args->start, "First second of the clip")
      ->check(Between(0, motion::kMaxClipFrames / motion::kMinFps, "s"));
  cmd->add_option("--end-s", args->end, "Up to this second (exclusive)")
      ->check(Between(0, motion::kMaxClipFrames / motion::kMinFps, "s"));
  cmd->callback([args] { RunFilter(*args); });
}

}  // namespace dart::cli
