#include "dart/tracking/rollout.h"

#include <chrono>
#include <cmath>

#include "dart/core/error.h"
#include "dart/sim/contacts.h"

namespace dart::tracking {
namespace {

// Appends the scene's current state as frame `row` of `clip`. A robot-box contact counts when
// any physics step of the control step that led here made it (`step`; none for the first row).
void Record(const sim::Scene& scene, int row, motion::Clip& clip,
            const sim::StepResult* step = nullptr) {
  const mjData* d = scene.data();
  const sim::SceneIds& ids = scene.ids();
  for (int k = 0; k < 3; ++k) clip.root_pos(row, k) = d->qpos[ids.root_qpos + k];
  for (int k = 0; k < 4; ++k) clip.root_quat(row, k) = d->qpos[ids.root_qpos + 3 + k];
  clip.joint_pos.row(row) = scene.pd().JointPositions(d).transpose();
  if (scene.has_box()) {
    for (int k = 0; k < 3; ++k) clip.object_pos(row, k) = d->qpos[ids.box_qpos + k];
    for (int k = 0; k < 4; ++k) clip.object_quat(row, k) = d->qpos[ids.box_qpos + 3 + k];
  }
  const sim::ContactSummary c = sim::QueryContacts(scene);
  auto box = [&](int now, int i) {
    return now > 0 || (step != nullptr && step->box_touched[static_cast<size_t>(i)]) ? 1.0 : 0.0;
  };
  const double flags[] = {box(c.left_hand_box, 0),           box(c.right_hand_box, 1),
                          box(c.left_foot_box, 2),           box(c.right_foot_box, 3),
                          c.left_foot_floor > 0 ? 1.0 : 0.0, c.right_foot_floor > 0 ? 1.0 : 0.0,
                          c.non_foot_floor > 0 ? 1.0 : 0.0};
  for (int k = 0; k < static_cast<int>(std::size(flags)); ++k) clip.contacts(row, k) = flags[k];
}

void Resize(motion::Clip& clip, int rows, bool with_object) {
  clip.root_pos.conservativeResize(rows, 3);
  clip.root_quat.conservativeResize(rows, 4);
  clip.joint_pos.conservativeResize(rows, sim::kNumJoints);
  clip.contacts.conservativeResize(rows, static_cast<int>(RolloutContactNames().size()));
  if (with_object) {
    clip.object_pos.conservativeResize(rows, 3);
    clip.object_quat.conservativeResize(rows, 4);
  }
}

}  // namespace

RolloutResult RunRollout(sim::Scene& scene, Tracker& tracker, const motion::Clip& reference,
                         const RolloutOptions& options, Progress* progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double control_rate = 1.0 / scene.control_dt();
  if (reference.frames() < 1) Fail("rollout: the reference has no frames");
  if (std::abs(reference.fps - control_rate) > 1e-6 * control_rate) {
    Fail(
        "rollout: the reference is at {} fps but the scene's control rate is {} Hz; resample "
        "it (dart import FILE --fps {} -o clip.npz)",
        reference.fps, control_rate, control_rate);
  }
  if (options.start_frame < 0 || options.start_frame >= reference.frames()) {
    Fail("rollout: start frame {} is outside the reference's {} frames", options.start_frame,
         reference.frames());
  }
  int last = reference.frames() - 1;
  if (options.max_frames > 0) last = std::min(last, options.start_frame + options.max_frames - 1);

  RolloutResult result;
  result.start_frame = options.start_frame;
  result.reference_frames = last - options.start_frame + 1;
  motion::Clip& out = result.rollout;
  out.fps = reference.fps;
  out.contact_names = RolloutContactNames();
  out.metadata = reference.metadata;
  out.metadata["rollout_tracker"] = tracker.name();
  out.metadata["rollout_start_frame"] = std::to_string(options.start_frame);
  Resize(out, result.reference_frames, scene.has_box());

  scene.SetState(reference, options.start_frame);
  tracker.Reset(reference, options.start_frame, scene);
  if (const motion::Clip* start = tracker.StartReference()) {
    if (start->frames() != reference.frames()) {
      Fail("rollout: tracker '{}' starts from a clip of {} frames, the reference has {}",
           tracker.name(), start->frames(), reference.frames());
    }
    scene.SetState(*start, options.start_frame);
  }
  const sim::FallDetector fall(options.fall);
  Record(scene, 0, out);
  int rows = 1;
  result.completed = true;
  for (int frame = options.start_frame + 1; frame <= last; ++frame) {
    const sim::PdCommand command = tracker.Act(scene, frame);
    const sim::StepResult step = scene.Step(command);
    result.max_saturated = std::max(result.max_saturated, step.saturated_max);
    if (!step.status.ok()) {
      result.completed = false;
      result.sim_status = step.status;
      result.reason = fmt::format("simulation error at frame {}: {}", frame, step.status.message);
      break;
    }
    Record(scene, rows++, out, &step);
    if (progress) progress->Tick();
    const sim::FallCheck check = fall.Check(scene, sim::FallReference::FromClip(reference, frame));
    if (check.fallen) {
      result.fell = true;
      result.reason = fmt::format("fell at frame {} ({:.2f} s): {}", frame,
                                  (frame - options.start_frame) / reference.fps, check.reason);
      if (options.stop_on_fall) {
        result.completed = false;
        break;
      }
    }
  }
  if (result.fell) result.completed = false;
  Resize(out, rows, scene.has_box());
  result.frames = rows;
  result.tracked_duration = (rows - 1) / reference.fps;
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace dart::tracking
