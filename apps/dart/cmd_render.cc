// dart render CLIP [--with ROLLOUT] -o out.png|out.mp4|out.gif: a headless picture of a clip, or
// of a reference and a rollout side by side, drawn from the robot model's collision geoms.
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/render/render_file.h"
#include "dart/robot/robot_model.h"

namespace dart::cli {

void AddRenderCommand(CLI::App& app) {
  auto* render = app.add_subcommand(
      "render", "Draw a clip (or a reference and a rollout side by side) to .png, .mp4 or .gif");
  struct Args {
    std::string clip;
    std::string rollout;
    std::string output;
    std::string model;
    render::RenderOptions options;
  };
  auto args = std::make_shared<Args>();
  render->add_option("clip", args->clip, "Motion clip (.npz or LAFAN1 .csv)")->required();
  render->add_option("--with", args->rollout, "A rollout clip drawn beside CLIP");
  render->add_option("-o,--output", args->output, "Output file: .png, .mp4 or .gif")->required();
  render
      ->add_option("--fps", args->options.fps,
                   "Video frame rate (default: the clip's for .mp4, at most 15 for .gif)")
      ->check(Between(motion::kMinFps, motion::kMaxFps, "fps"));
  render
      ->add_option("--width", args->options.width,
                   "Width of one frame in px (default 400 px per view, 240 for .gif)")
      ->check(Between(16, 4096, "px"));
  render
      ->add_option("--frame", args->options.frame,
                   ".png: draw this frame only (default: a contact sheet)")
      ->check(Between(0, motion::kMaxClipFrames));
  render
      ->add_option("--sheet", args->options.sheet_frames,
                   ".png contact sheet: number of evenly spaced frames")
      ->capture_default_str()
      ->check(Between(1, 100));
  render->add_option("--model", args->model, "Robot MJCF (default configs/robots/g1_29dof.xml)");
  render->callback([args] {
    const robot::RobotModel model =
        args->model.empty() ? robot::RobotModel::Load() : robot::RobotModel::Load(args->model);
    const motion::Clip reference = motion::ReadClip(args->clip);
    std::vector<render::RenderPanel> panels;
    motion::Clip rollout;
    if (args->rollout.empty()) {
      panels.push_back({&reference, std::filesystem::path(args->clip).filename().string()});
    } else {
      rollout = motion::ReadClip(args->rollout);
      panels.push_back({&reference, "reference"});
      panels.push_back({&rollout, "rollout"});
    }
    const render::RenderResult result =
        render::RenderToFile(model, std::move(panels), args->output, args->options);
    if (result.fps > 0) {
      fmt::print("{}: {} frames of {}x{} at {:.4g} fps{}\n", args->output, result.frames,
                 result.file_size.width, result.file_size.height, result.fps,
                 result.codec.empty() ? "" : fmt::format(" ({})", result.codec));
    } else {
      fmt::print("{}: {}x{}, {} frame{}\n", args->output, result.file_size.width,
                 result.file_size.height, result.frames, result.frames == 1 ? "" : "s");
    }
  });
}

}  // namespace dart::cli
