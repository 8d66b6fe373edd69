#include "dart/seeds/seed_options.h"

#include <fmt/ranges.h>

#include <algorithm>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/seeds/seed_scripts.h"

namespace dart::seeds {
namespace {

// Reads `distance` and `angle_deg` lists (or `height` and `distance` for the hand-off) of the
// same length into goal pairs.
std::vector<Eigen::Vector2d> ReadPairs(const Config& s, const std::string& a, const std::string& b,
                                       const std::vector<Eigen::Vector2d>& fallback) {
  if (!s.Has(a) && !s.Has(b)) return fallback;
  const std::vector<double> x = s.GetDoubles(a);
  const std::vector<double> y = s.GetDoubles(b);
  if (x.size() != y.size() || x.empty()) {
    Fail("{}: {}.{} and {}.{} must be non-empty lists of the same length (got {} and {})", s.file(),
         s.prefix(), a, s.prefix(), b, x.size(), y.size());
  }
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < x.size(); ++i) out.emplace_back(x[i], y[i]);
  return out;
}

// The built-in per-task overrides (configs/seeds/default.yaml shows them under `tasks`): pushes
// lean less (more forward margin when the hands leave the box), put the palms nearer the rear
// face's edges (more hold on the box's yaw) and walk a slower step (docs/seeds.md, "Pushes that
// arrive"); the kick and the hand-off, which
// do not walk, keep the slower pace of the first seeds (with the walking tasks' faster one
// their fitness drops: docs/seeds.md, the panels).
constexpr const char* kTaskDefaults = R"(
push:
  body: {lean: 0.02, push_spread: 0.12}
  gait: {single_support: 0.45, double_support: 0.25}
kick: {gait: {weight_shift: 0.4}, script: {stand: 0.3}}
handoff:
  gait: {weight_shift: 0.4, single_support: 0.4}
  script: {stand: 0.3, reach: 1.0, lift: 1.0}
)";

// The gait, body and script keys of a section (the shared ones, or a task's overrides), with
// the values already in the options as defaults.
void ReadGait(const Config& g, GaitOptions& ga) {
  ga.step_length = g.GetDouble("step_length", ga.step_length, Range::Between(0.02, 0.6));
  ga.step_width = g.GetDouble("step_width", ga.step_width, Range::Between(0.0, 0.5));
  ga.double_support = g.GetDouble("double_support", ga.double_support, Range::Between(0.02, 2));
  ga.single_support = g.GetDouble("single_support", ga.single_support, Range::Between(0.1, 3));
  ga.swing_height = g.GetDouble("swing_height", ga.swing_height, Range::Between(0.0, 0.3));
  ga.weight_shift = g.GetDouble("weight_shift", ga.weight_shift, Range::Between(0.02, 3));
  ga.preview_time = g.GetDouble("preview_time", ga.preview_time, Range::Between(0.1, 5));
}

void ReadBody(const Config& b, BodyOptions& bo) {
  bo.crouch = b.GetDouble("crouch", bo.crouch, Range::Between(0, 0.5));
  bo.push_crouch = b.GetDouble("push_crouch", bo.push_crouch, Range::Between(0, 0.5));
  bo.grasp_height = b.GetDouble("grasp_height", bo.grasp_height, Range::Between(0, 3));
  bo.push_height = b.GetDouble("push_height", bo.push_height, Range::Between(0, 3));
  bo.push_spread = b.GetDouble("push_spread", bo.push_spread, Range::Between(0, 0.5));
  bo.hand_offset = b.GetDouble("hand_offset", bo.hand_offset, Range::Between(-0.1, 0.1));
  bo.reach = b.GetDouble("reach", bo.reach, Range::Between(0.1, 3));
  bo.carry_height = b.GetDouble("carry_height", bo.carry_height, Range::Between(0.1, 3));
  bo.carry_reach = b.GetDouble("carry_reach", bo.carry_reach, Range::Between(0.1, 3));
  bo.lean = b.GetDouble("lean", bo.lean, Range::Between(-0.1, 0.1));
  bo.hinge = b.GetDouble("hinge", bo.hinge, Range::Between(0, 1.5));
  bo.push_hinge = b.GetDouble("push_hinge", bo.push_hinge, Range::Between(0, 1.5));
  bo.pregrasp = b.GetDouble("pregrasp", bo.pregrasp, Range::Between(0, 0.5));
}

void ReadScript(const Config& s, ScriptOptions& sc) {
  auto dur = [&](const char* key, double& v) { v = s.GetDouble(key, v, Range::Between(0, 20)); };
  dur("stand", sc.stand);
  dur("approach", sc.approach);
  dur("reach", sc.reach);
  dur("grip", sc.grip);
  dur("lift", sc.lift);
  dur("lower", sc.lower);
  dur("release", sc.release);
  dur("push_release", sc.push_release);
  dur("carry_overlap", sc.carry_overlap);
  dur("settle", sc.settle);
  dur("present_hold", sc.present_hold);
  sc.present_rise = s.GetDouble("present_rise", sc.present_rise, Range::Between(0, 0.9));
  dur("kick_back", sc.kick_back);
  dur("kick_return", sc.kick_return);
  dur("kick_backswing", sc.kick_backswing);
  dur("kick_height", sc.kick_height);
  dur("kick_standoff", sc.kick_standoff);
  sc.kick_foot_yaw = s.GetDouble("kick_foot_yaw", sc.kick_foot_yaw, Range::Between(0, 1.6));
  sc.kick_speed_ratio =
      s.GetDouble("kick_speed_ratio", sc.kick_speed_ratio, Range::Between(0.1, 5.0));
  sc.kick_follow = s.GetDouble("kick_follow", sc.kick_follow, Range::Between(0.0, 0.5));
  for (const double v : {sc.reach, sc.lift, sc.lower, sc.release, sc.kick_back, sc.kick_return}) {
    if (v < 0.05) Fail("{}: script durations of moving phases must be >= 0.05 s", s.file());
  }
}

}  // namespace

SeedOptions SeedOptions::FromConfig(const Config& section) {
  SeedOptions o;
  for (const SeedScript& script : SeedScriptRegistry()) {
    o.goals.by_task[script.task] = script.default_goals;
  }

  o.fps = section.GetDouble("fps", o.fps, Range::Between(10, 1000));
  o.filter = section.GetBool("filter", o.filter);
  o.filter_config = section.GetString("filter_config", o.filter_config);
  o.goal_tolerance = section.GetDouble("goal_tolerance", o.goal_tolerance, Range::Between(1e-4, 1));
  o.goal_iterations =
      static_cast<int>(section.GetInt("goal_iterations", o.goal_iterations, Range::Between(1, 20)));

  ReadGait(section.Section("gait", true), o.gait);

  const Config i = section.Section("ik", true);
  SeedIkOptions& ik = o.ik;
  ik.max_iterations =
      static_cast<int>(i.GetInt("max_iterations", ik.max_iterations, Range::Between(1, 10000)));
  ik.foot_weight = i.GetDouble("foot_weight", ik.foot_weight, Range::AtLeast(0));
  ik.foot_position_tolerance =
      i.GetDouble("foot_position_tolerance", ik.foot_position_tolerance, Range::Between(1e-6, 1));
  ik.foot_orientation_tolerance = i.GetDouble(
      "foot_orientation_tolerance", ik.foot_orientation_tolerance, Range::Between(1e-6, 1));
  ik.com_weight = i.GetDouble("com_weight", ik.com_weight, Range::AtLeast(0));
  ik.com_tolerance = i.GetDouble("com_tolerance", ik.com_tolerance, Range::Between(1e-6, 1));
  ik.com_height_weight = i.GetDouble("com_height_weight", ik.com_height_weight, Range::AtLeast(0));
  ik.com_height_tolerance =
      i.GetDouble("com_height_tolerance", ik.com_height_tolerance, Range::Between(1e-6, 1));
  ik.hand_weight = i.GetDouble("hand_weight", ik.hand_weight, Range::AtLeast(0));
  ik.hand_tolerance = i.GetDouble("hand_tolerance", ik.hand_tolerance, Range::Between(1e-6, 1));
  ik.free_hand_weight = i.GetDouble("free_hand_weight", ik.free_hand_weight, Range::AtLeast(0));
  ik.free_hand_tolerance =
      i.GetDouble("free_hand_tolerance", ik.free_hand_tolerance, Range::Between(1e-6, 10));
  ik.pelvis_weight = i.GetDouble("pelvis_weight", ik.pelvis_weight, Range::AtLeast(0));
  ik.hinge_weight = i.GetDouble("hinge_weight", ik.hinge_weight, Range::AtLeast(0));
  ik.palm_orientation_weight =
      i.GetDouble("palm_orientation_weight", ik.palm_orientation_weight, Range::AtLeast(0));
  ik.posture_weight = i.GetDouble("posture_weight", ik.posture_weight, Range::Between(0, 10));
  ik.default_pull = i.GetDouble("default_pull", ik.default_pull, Range::Between(0, 1));

  ReadBody(section.Section("body", true), o.body);
  ReadScript(section.Section("script", true), o.script);

  // Per-task overrides of the shared gait, body and script keys: the built-in ones
  // (kTaskDefaults), then the section's tasks.<task> keys; both win over the shared keys.
  const Config tasks = section.Section("tasks", true);
  for (const std::string& name : tasks.Keys()) {
    if (std::ranges::find(SeedTaskNames(), name) == SeedTaskNames().end()) {
      Fail("{}: tasks.{}: not a seed task (expected one of {})", tasks.file(), name,
           fmt::join(SeedTaskNames(), ", "));
    }
  }
  const Config builtin = Config::Parse(kTaskDefaults, "<built-in seed task defaults>");
  for (const std::string& name : SeedTaskNames()) {
    TaskPhases phases{o.gait, o.body, o.script};
    for (const Config* c : {&builtin, &tasks}) {
      const Config t = c->Section(name, true);
      ReadGait(t.Section("gait", true), phases.gait);
      ReadBody(t.Section("body", true), phases.body);
      ReadScript(t.Section("script", true), phases.script);
    }
    o.tasks[name] = phases;
  }

  const Config d = section.Section("goals", true);
  for (const SeedScript& script : SeedScriptRegistry()) {
    const auto [a, b] = GoalKeys(script.goal_form);
    auto& pairs = o.goals.by_task[script.task];
    pairs = ReadPairs(d.Section(script.task, true), a, b, pairs);
  }

  section.CheckNoUnknownKeys();
  return o;
}

const std::vector<Eigen::Vector2d>& DefaultGoals::Of(const std::string& task) const {
  static const std::vector<Eigen::Vector2d> kNone;
  const auto it = by_task.find(task);
  return it == by_task.end() ? kNone : it->second;
}

SeedOptions SeedOptions::ForTask(const std::string& task) const {
  SeedOptions o = *this;
  const auto it = tasks.find(task);  // every seed task after FromConfig
  if (it != tasks.end()) {
    o.gait = it->second.gait;
    o.body = it->second.body;
    o.script = it->second.script;
  }
  return o;
}

SeedOptions SeedOptions::Load(const std::string& path) {
  return FromConfig(Config::Load(path.empty() ? ConfigPath("seeds/default.yaml").string() : path));
}

}  // namespace dart::seeds
