// dart import FILE -o clip.npz: reads a motion (.npz in the mjlab/BeyondMimic or demo layout, or
// a LAFAN1 G1 .csv), cuts a window, resamples (50 fps by default), fills body poses by forward
// kinematics through our G1 model and writes our clip layout (docs/formats.md).
// dart inspect clip.npz [--json]: frames, root and box paths, joint ranges against the model's
// joint limits, contacts and metadata.
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_checks.h"
#include "commands.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/clip_stats.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/resample.h"
#include "dart/tasks/task_registry.h"

namespace dart::cli {
namespace {

using motion::Clip;

std::filesystem::path ModelPath(const std::string& option) {
  return option.empty() ? ConfigPath("robots/g1_29dof.xml") : std::filesystem::path(option);
}

std::optional<int> ParseFrame(std::string_view s, const std::string& spec) {
  if (s.empty()) return std::nullopt;
  int v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || v < 0) {
    Fail("--frames {}: expected A:B with non-negative frame numbers (A or B may be empty)", spec);
  }
  return v;
}

struct ImportArgs {
  std::string input, output, model;
  double fps_in = 0, fps_out = 50;
  std::optional<double> start, end;
  std::string frames, task;
  bool no_fk = false, store = false;
};

void RunImport(const ImportArgs& a) {
  if (a.output.size() < 4 || !a.output.ends_with(".npz")) {
    Fail("-o {}: the output must be an .npz file", a.output);
  }
  motion::ImportOptions o;
  o.fps_in = a.fps_in;
  o.fps_out = a.fps_out;
  o.start_s = a.start;
  o.end_s = a.end;
  if (!a.frames.empty()) {
    const size_t colon = a.frames.find(':');
    if (colon == std::string::npos)
      Fail("--frames {}: expected A:B (first:last, last excluded)", a.frames);
    o.first_frame = ParseFrame(std::string_view(a.frames).substr(0, colon), a.frames);
    o.last_frame = ParseFrame(std::string_view(a.frames).substr(colon + 1), a.frames);
  }
  motion::MjModelPtr model;
  if (!a.no_fk) model = motion::LoadMjModel(ModelPath(a.model));
  Clip clip = motion::ImportClip(a.input, o, model.get());
  if (!a.task.empty()) clip.metadata["task"] = a.task;
  motion::WriteClipNpz(clip, a.output, !a.store);
  fmt::print("{}: {} frames at {} fps ({:.2f} s){}{}, from {}\n", a.output, clip.frames(), clip.fps,
             clip.duration(),
             clip.has_bodies() ? fmt::format(", {} bodies", clip.num_bodies()) : "",
             clip.has_object() ? ", with object" : "", a.input);
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json PathJson(const motion::PathStats& p) {
  return {{"start", Vec(p.start)},
          {"end", Vec(p.end)},
          {"path_length_xy", p.path_length_xy},
          {"displacement_xy", p.displacement_xy},
          {"min_z", p.min_z},
          {"max_z", p.max_z}};
}

nlohmann::json Limit(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string Xyz(const Eigen::Vector3d& v) {
  return fmt::format("({:.3f}, {:.3f}, {:.3f})", v.x(), v.y(), v.z());
}

void PrintTable(const std::string& file, const Clip& clip, const motion::ClipStats& s,
                const std::string& model) {
  fmt::print("{}\n", file);
  fmt::print("  frames     {} at {} fps, {:.3f} s\n", s.frames, s.fps, s.duration);
  fmt::print("  bodies     {}\n", clip.has_bodies() ? std::to_string(clip.num_bodies()) : "none");
  fmt::print("  root       start {} end {}\n", Xyz(s.root.start), Xyz(s.root.end));
  fmt::print(
      "             travelled {:.3f} m (xy path), {:.3f} m start to end, height {:.3f} .. "
      "{:.3f} m\n",
      s.root.path_length_xy, s.root.displacement_xy, s.root.min_z, s.root.max_z);
  if (s.object) {
    fmt::print("  object     start {} end {}\n", Xyz(s.object->start), Xyz(s.object->end));
    fmt::print(
        "             travelled {:.3f} m (xy path), {:.3f} m start to end, height {:.3f} .. "
        "{:.3f} m\n",
        s.object->path_length_xy, s.object->displacement_xy, s.object->min_z, s.object->max_z);
  } else {
    fmt::print("  object     none\n");
  }
  fmt::print("\n  {:<28} {:>8} {:>8} {:>8} {:>8} {:>7} {:>9}\n", "joint (rad)", "min", "max",
             "lower", "upper", "frames", "worst");
  int violating = 0;
  for (const auto& j : s.joints) {
    const bool bad = j.violation_frames > 0;
    violating += bad;
    fmt::print("  {:<28} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>7} {:>9}\n", j.name, j.min, j.max,
               j.lower, j.upper, bad ? std::to_string(j.violation_frames) : "",
               bad ? fmt::format("{:.4f}", j.worst_excess) : "");
  }
  fmt::print(
      "  {} of 29 joints leave their limits ({}; 'frames' = frames outside, 'worst' = "
      "largest excess)\n",
      violating, model);
  if (!s.contacts.empty()) {
    fmt::print("\n  contacts\n");
    for (const auto& c : s.contacts)
      fmt::print("    {:<20} {:5.1f} % of frames\n", c.name, 100 * c.fraction);
  }
  if (!clip.metadata.empty()) {
    fmt::print("\n  metadata\n");
    for (const auto& [k, v] : clip.metadata) fmt::print("    {:<20} {}\n", k, v);
  }
}

void RunInspect(const std::string& file, bool json, const std::string& model_option,
                double fps_in) {
  const Clip clip = motion::ReadClip(file, fps_in > 0 ? fps_in : 30.0);
  const std::filesystem::path model_path = ModelPath(model_option);
  const motion::MjModelPtr model = motion::LoadMjModel(model_path);
  const motion::JointLimits limits = motion::G1JointLimits(model.get());
  const motion::ClipStats s = motion::ComputeClipStats(clip, &limits);
  if (!json) {
    PrintTable(file, clip, s, model_path.filename().string());
    return;
  }
  nlohmann::json out = {{"file", file},
                        {"frames", s.frames},
                        {"fps", s.fps},
                        {"duration", s.duration},
                        {"num_bodies", clip.num_bodies()},
                        {"body_names", clip.body_names},
                        {"root", PathJson(s.root)},
                        {"object", s.object ? PathJson(*s.object) : nlohmann::json()},
                        {"limits_model", model_path.string()},
                        {"metadata", clip.metadata}};
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& j : s.joints) {
    joints.push_back({{"name", j.name},
                      {"min", j.min},
                      {"max", j.max},
                      {"lower", Limit(j.lower)},
                      {"upper", Limit(j.upper)},
                      {"violation_frames", j.violation_frames},
                      {"worst_excess", j.worst_excess}});
  }
  out["joints"] = joints;
  nlohmann::json contacts = nlohmann::json::object();
  for (const auto& c : s.contacts) contacts[c.name] = c.fraction;
  out["contacts"] = contacts;
  fmt::print("{}\n", out.dump(2));
}

}  // namespace

void AddMotionCommands(CLI::App& app) {
  auto args = std::make_shared<ImportArgs>();
  auto* import_cmd = app.add_subcommand(
      "import", "Convert a motion (.npz or LAFAN1 G1 .csv) into a clip .npz (docs/formats.md)");
  import_cmd->add_option("file", args->input, "input motion (.npz or .csv)")
      ->required()
      ->check(CLI::ExistingFile);
  import_cmd->add_option("-o,--output", args->output, "output clip .npz")->required();
  import_cmd
      ->add_option("--fps-in", args->fps_in,
                   "input frame rate (CSV default 30; overrides an npz's fps)")
      ->check(Between(motion::kMinFps, motion::kMaxFps, "fps"));
  import_cmd->add_option("--fps", args->fps_out, "output frame rate")
      ->capture_default_str()
      ->check(Between(motion::kMinFps, motion::kMaxFps, "fps"));
  auto* start =
      import_cmd->add_option("--start", args->start, "first second of the window (inclusive)")
          ->check(Between(0, motion::kMaxClipFrames / motion::kMinFps, "s"));
  auto* end = import_cmd->add_option("--end", args->end, "end of the window in seconds (exclusive)")
                  ->check(Between(0, motion::kMaxClipFrames / motion::kMinFps, "s"));
  auto* frames = import_cmd->add_option(
      "--frames", args->frames, "window of input frames A:B (A included, B excluded, like Python)");
  frames->excludes(start)->excludes(end);
  import_cmd->add_option("--model", args->model,
                         "MJCF for forward kinematics (default configs/robots/g1_29dof.xml)");
  import_cmd
      ->add_option("--task", args->task,
                   "record the task the clip belongs to (metadata 'task', what `dart "
                   "tracker train --task auto` reads)")
      ->check(CLI::IsMember(tasks::TaskNames()));
  import_cmd->add_flag("--no-fk", args->no_fk, "do not fill body poses by forward kinematics");
  import_cmd->add_flag("--store", args->store,
                       "write the npz uncompressed (np.savez) instead of deflated");
  import_cmd->callback([args] { RunImport(*args); });

  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto model = std::make_shared<std::string>();
  auto fps_in = std::make_shared<double>(0);
  auto* inspect = app.add_subcommand("inspect", "Summarise a clip: paths, joint ranges and limits");
  inspect->add_option("file", *file, "clip .npz (or LAFAN1 .csv)")
      ->required()
      ->check(CLI::ExistingFile);
  inspect->add_flag("--json", *json, "machine-readable output");
  inspect->add_option("--model", *model,
                      "MJCF with the joint limits (default configs/robots/g1_29dof.xml)");
  inspect->add_option("--fps-in", *fps_in, "frame rate of a .csv input (default 30)")
      ->check(Between(motion::kMinFps, motion::kMaxFps, "fps"));
  inspect->callback([file, json, model, fps_in] { RunInspect(*file, *json, *model, *fps_in); });
}

}  // namespace dart::cli
