// What the rollout benchmarks track, and the yardstick they divide by.
//
// References (built once per process, on first use, the way the evaluator gets them):
//   standing   1 s of the default pose at 50 fps, the box on the floor 0.6 m ahead (synthetic)
//   demo       the shared OMOMO demo (`dart import` of it: 50 fps, bodies by FK), task pick_place
//   walk_0_10  the LAFAN1 walk, 0-10 s (`dart import … --start 0 --end 10`), task none
//   push_00, kick_00, handoff_00, pick_place_00
//              the first default seed of each task (`dart seeds make --task T`: same goal, same
//              options), with its box
// The scene is the one `dart eval CLIP --task T` builds (the task's box, from the clip's
// metadata where it has one; no box for task none).
//
// The yardstick, "bare physics": the PD commands a tracker sent during one rollout, replayed
// from the same start state with the PD law written by hand around mj_step (no tracker, no
// recording, no checks). The replay simulates the same trajectory as the rollout (same states,
// same contacts), so a rollout's time over its replay's is what the tracker and the rollout
// engine add to the physics of that very motion.
#pragma once

#include <mujoco/mujoco.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bench_clock.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/motion/clip.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/resample.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_maker.h"
#include "dart/seeds/seed_options.h"
#include "dart/sim/scene.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/tracker.h"

namespace dart::bench {

struct Reference {
  std::string name;
  std::string task;  // the task `dart eval --task` would be given
  motion::Clip clip;
  sim::SceneOptions scene;
};

inline std::filesystem::path SharedDemo() {
  return SharedDir() / "data/demos/omomo_sub3_largebox_003_g1.npz";
}
inline std::filesystem::path SharedWalk() {
  return SharedDir() / "data/demos/lafan1_g1_walk2_subject1.csv";
}

inline const std::vector<std::string>& ReferenceNames() {
  static const std::vector<std::string> names = {
      "standing", "demo", "walk_0_10", "push_00", "kick_00", "handoff_00", "pick_place_00"};
  return names;
}

inline motion::Clip StandingReference(int frames = 51) {
  const robot::RobotModel robot = robot::RobotModel::Load();
  const Eigen::VectorXd qpos = robot.DefaultQpos();
  motion::Clip clip;
  clip.fps = 50;
  clip.root_pos.resize(frames, 3);
  clip.root_quat.resize(frames, 4);
  clip.joint_pos.resize(frames, 29);
  clip.object_pos.resize(frames, 3);
  clip.object_quat.resize(frames, 4);
  for (int t = 0; t < frames; ++t) {
    clip.root_pos.row(t) = qpos.segment<3>(0).transpose();
    clip.root_quat.row(t) = qpos.segment<4>(3).transpose();
    clip.joint_pos.row(t) = qpos.segment<29>(7).transpose();
    clip.object_pos.row(t) << 0.6, 0.0, 0.15;
    clip.object_quat.row(t) << 1, 0, 0, 0;
  }
  return clip;
}

namespace detail {

// The evaluator's scene for `clip` under `task_name` (EvaluateReference's box rule).
inline sim::SceneOptions EvaluatorScene(const std::string& task_name, const motion::Clip& clip) {
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(task_name);
  sim::SceneOptions o;
  o.with_box = task->has_box();
  if (task->has_box()) {
    const tasks::BoxSpec box = tracking::ResolveBox(*task, clip, {});
    o.box_size = box.size;
    o.box_mass = box.mass;
    o.box_friction = box.friction;
  }
  return o;
}

inline Reference Build(const std::string& name) {
  Reference r;
  r.name = name;
  if (name == "standing") {
    r.task = "none";
    r.clip = StandingReference();
    return r;  // the default scene: the box on the floor ahead, as the reference has it
  }
  if (name == "demo" || name == "walk_0_10") {
    const bool demo = name == "demo";
    const std::filesystem::path path = demo ? SharedDemo() : SharedWalk();
    if (!std::filesystem::exists(path)) {
      Fail("benchmark reference {}: {} not found", name, path.string());
    }
    motion::ImportOptions io;  // dart import's defaults: 50 fps out
    if (!demo) {
      io.start_s = 0.0;
      io.end_s = 10.0;
    }
    const motion::MjModelPtr fk = motion::LoadMjModel(ConfigPath("robots/g1_29dof.xml"));
    r.task = demo ? "pick_place" : "none";
    r.clip = motion::ImportClip(path, io, fk.get());
  } else {
    const std::string task_name = name.substr(0, name.rfind('_'));
    const std::unique_ptr<tasks::Task> task = tasks::LoadTask(task_name);
    const seeds::SeedOptions options = seeds::SeedOptions::Load();
    const robot::RobotModel robot = robot::RobotModel::Load();
    const std::vector<Eigen::VectorXd> goals = seeds::DefaultSeedGoals(*task, options);
    if (goals.empty()) {
      Fail("benchmark reference {}: the task has no default seed goal", name);
    }
    r.task = task_name;
    r.clip = seeds::MakeSeed(*task, goals.front(), robot, options, 0).clip;
  }
  r.scene = EvaluatorScene(r.task, r.clip);
  return r;
}

}  // namespace detail

// The named reference, built on first use (seeds take seconds to author) and kept.
inline const Reference& GetReference(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<Reference>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<Reference>(detail::Build(name));
  }
  return *slot;
}

// Forwards to a tracker and keeps what the yardstick needs: the start clip of the rollout and
// every command sent.
class RecordingTracker : public tracking::Tracker {
 public:
  explicit RecordingTracker(tracking::Tracker& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  void Reset(const motion::Clip& reference, int start_frame, const sim::Scene& scene) override {
    inner_.Reset(reference, start_frame, scene);
    const motion::Clip* start = inner_.StartReference();
    start_ = start != nullptr ? *start : reference;
    start_frame_ = start_frame;
    commands_.clear();
  }
  sim::PdCommand Act(const sim::Scene& scene, int frame) override {
    commands_.push_back(inner_.Act(scene, frame));
    return commands_.back();
  }
  const motion::Clip* StartReference() const override { return inner_.StartReference(); }
  nlohmann::json Diagnostics() const override { return inner_.Diagnostics(); }

  const motion::Clip& start() const { return start_; }
  int start_frame() const { return start_frame_; }
  const std::vector<sim::PdCommand>& commands() const { return commands_; }

 private:
  tracking::Tracker& inner_;
  motion::Clip start_;
  int start_frame_ = 0;
  std::vector<sim::PdCommand> commands_;
};

// Bare physics: from the rollout's start state, each recorded command held for `decimation`
// physics steps, the unitree PD law (PdTorque's arithmetic, clamped to the effort limits)
// written into ctrl before each mj_step. Returns the physics steps taken.
// Not inlined, so that callgrind counts it apart (benchmarks/callgrind_ratio.sh).
[[gnu::noinline]] inline int64_t BareReplay(sim::Scene& scene, const motion::Clip& start,
                                            int start_frame,
                                            const std::vector<sim::PdCommand>& commands) {
  scene.SetState(start, start_frame);
  const mjModel* m = scene.model();
  mjData* d = scene.mutable_data();
  const auto& joints = scene.joints();
  const int decimation = scene.options().decimation;
  int64_t steps = 0;
  for (const sim::PdCommand& c : commands) {
    for (int k = 0; k < decimation; ++k) {
      int i = 0;
      for (const auto& j : joints) {
        const double tau = c.kp[i] * (c.q[i] - d->qpos[j.qpos_adr]) +
                           c.kd[i] * (c.dq[i] - d->qvel[j.dof_adr]) + c.tau[i];
        d->ctrl[j.actuator_id] = std::clamp(tau, -j.effort, j.effort);
        ++i;
      }
      mj_step(m, d);
      ++steps;
    }
  }
  return steps;
}

}  // namespace dart::bench
