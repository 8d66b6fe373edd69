#include "dart/tracking/evaluation.h"

#include <fmt/format.h>

#include <array>

#include "dart/core/error.h"
#include "dart/motion/object_metadata.h"
#include "dart/sim/scene.h"

namespace dart::tracking {
tasks::BoxSpec ResolveBox(const tasks::Task& task, const motion::Clip& reference,
                          const BoxOverrides& overrides) {
  tasks::BoxSpec box = task.spec().box.value_or(tasks::BoxSpec{});
  const motion::ObjectProperties meta = motion::ReadObjectProperties(reference, "reference clip");
  if (meta.size) box.size = *meta.size;
  if (meta.mass) box.mass = *meta.mass;
  if (meta.friction) box.friction = *meta.friction;
  if (overrides.size) box.size = *overrides.size;
  if (overrides.mass) box.mass = *overrides.mass;
  if (overrides.friction) box.friction = *overrides.friction;
  motion::CheckObjectSize(box.size, "box size");
  motion::CheckObjectMass(box.mass, "box mass");
  motion::CheckObjectFriction(box.friction, "box friction");
  return box;
}

void StoreBox(const tasks::BoxSpec& box, motion::Clip& clip) {
  motion::WriteObjectProperties(box.size, box.mass, box.friction, clip);
}

sim::SceneOptions BoxSceneOptions(const std::optional<tasks::BoxSpec>& box) {
  sim::SceneOptions scene_options;
  scene_options.with_box = box.has_value();
  if (box) {
    scene_options.box_size = box->size;
    scene_options.box_mass = box->mass;
    scene_options.box_friction = box->friction;
  }
  return scene_options;
}

sim::SceneOptions TaskSceneOptions(const tasks::Task& task, const motion::Clip& reference,
                                   const BoxOverrides& overrides) {
  return BoxSceneOptions(task.has_box() ? std::optional(ResolveBox(task, reference, overrides))
                                        : std::nullopt);
}

EvalReport EvaluateReference(const tasks::Task& task, Tracker& tracker,
                             const motion::Clip& reference, const fitness::FitnessFunction& fit,
                             const EvalOptions& options) {
  if (task.has_box() && !reference.has_object()) {
    Fail("task '{}' moves a box but the reference has no object pose (object_pos_w/object_quat_w)",
         task.name());
  }
  EvalReport report;
  report.task = task.name();
  report.tracker = tracker.name();

  if (task.has_box()) report.box = ResolveBox(task, reference, options.box);
  sim::Scene scene(BoxSceneOptions(report.box));

  const int start = options.rollout.start_frame;
  int last = reference.frames() - 1;
  if (options.rollout.max_frames > 0) last = std::min(last, start + options.rollout.max_frames - 1);
  std::unique_ptr<Progress> progress;
  if (options.progress) {
    progress = std::make_unique<Progress>(fmt::format("eval {} ({})", task.name(), tracker.name()),
                                          std::max(1, last - start));
  }
  report.rollout = RunRollout(scene, tracker, reference, options.rollout, progress.get());
  report.tracker_diagnostics = tracker.Diagnostics();
  report.errors = ComputeTrackingErrors(scene, reference, report.rollout.rollout, start);
  if (progress) progress->Done();
  if (report.box) StoreBox(*report.box, report.rollout.rollout);
  report.rollout.rollout.metadata["task"] = task.name();

  // Score against the part of the reference the rollout was asked to track.
  const motion::Clip tracked = motion::SliceFrames(reference, start, last + 1);
  const tasks::ContactSchedule schedule = task.ExpectedContacts(tracked);
  fitness::FitnessInputs inputs;
  inputs.reference = &tracked;
  inputs.rollout = &report.rollout.rollout;
  inputs.contacts.names.clear();
  for (const auto& pair : schedule.pairs) inputs.contacts.names.push_back(pair.Label());
  inputs.contacts.mask = schedule.expected;
  inputs.fell = report.rollout.fell;
  inputs.terminated_early = !report.rollout.completed && !report.rollout.fell;
  inputs.termination_reason = report.rollout.reason;
  inputs.task = task.name();
  report.fitness = fit.Evaluate(inputs);

  try {
    report.achieved_goal = task.AchievedGoal(report.rollout.rollout);
  } catch (const Error& e) {
    report.achieved_goal_error = e.what();
  }
  return report;
}

nlohmann::json TrackingErrors::ToJson() const {
  nlohmann::json j = {{"frames", frames},           {"pelvis_mean_m", pelvis_mean},
                      {"pelvis_max_m", pelvis_max}, {"joint_mean_rad", joint_mean},
                      {"joint_max_rad", joint_max}, {"hand_mean_m", hand_mean},
                      {"hand_max_m", hand_max}};
  if (has_box) {
    j["box_mean_m"] = box_mean;
    j["box_max_m"] = box_max;
    j["box_final"] = {box_final.x(), box_final.y(), box_final.z()};
    j["box_reference_final"] = {box_reference_final.x(), box_reference_final.y(),
                                box_reference_final.z()};
    j["box_final_error_m"] = box_final_error;
    j["box_max_lift_m"] = box_max_lift;
  }
  return j;
}

TrackingErrors ComputeTrackingErrors(const sim::Scene& scene, const motion::Clip& reference,
                                     const motion::Clip& rollout, int start_frame) {
  TrackingErrors e;
  e.frames = rollout.frames();
  if (e.frames == 0) return e;
  if (start_frame < 0 || start_frame + e.frames > reference.frames()) {
    Fail("tracking errors: rollout frames {}..{} are outside the reference's {} frames",
         start_frame, start_frame + e.frames - 1, reference.frames());
  }
  const mjModel* m = scene.model();
  robot::DataPtr d(mj_makeData(m));
  const sim::SceneIds& ids = scene.ids();
  std::array<int, sim::kNumJoints> qadr{};
  for (int j = 0; j < sim::kNumJoints; ++j)
    qadr[static_cast<size_t>(j)] = scene.joints()[j].qpos_adr;
  // Hand geom centres of a clip frame.
  auto hands = [&](const motion::Clip& c, int t) {
    for (int k = 0; k < 3; ++k) d->qpos[ids.root_qpos + k] = c.root_pos(t, k);
    for (int k = 0; k < 4; ++k) d->qpos[ids.root_qpos + 3 + k] = c.root_quat(t, k);
    for (int j = 0; j < sim::kNumJoints; ++j)
      d->qpos[qadr[static_cast<size_t>(j)]] = c.joint_pos(t, j);
    mj_kinematics(m, d.get());
    std::array<Eigen::Vector3d, 2> out;
    for (int h = 0; h < 2; ++h) {
      const int g = h == 0 ? ids.left_hand_geom : ids.right_hand_geom;
      out[static_cast<size_t>(h)] =
          Eigen::Vector3d(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]);
    }
    return out;
  };
  e.has_box = reference.has_object() && rollout.has_object();
  for (int i = 0; i < e.frames; ++i) {
    const int t = start_frame + i;
    const double pe = (rollout.root_pos.row(i) - reference.root_pos.row(t)).norm();
    e.pelvis_mean += pe;
    e.pelvis_max = std::max(e.pelvis_max, pe);
    const Eigen::VectorXd je = (rollout.joint_pos.row(i) - reference.joint_pos.row(t)).cwiseAbs();
    e.joint_mean += je.mean();
    e.joint_max = std::max(e.joint_max, je.maxCoeff());
    const auto hr = hands(rollout, i);
    const auto hf = hands(reference, t);
    for (int h = 0; h < 2; ++h) {
      const double he = (hr[static_cast<size_t>(h)] - hf[static_cast<size_t>(h)]).norm();
      e.hand_mean += he / 2;
      e.hand_max = std::max(e.hand_max, he);
    }
    if (e.has_box) {
      const double be = (rollout.object_pos.row(i) - reference.object_pos.row(t)).norm();
      e.box_mean += be;
      e.box_max = std::max(e.box_max, be);
      e.box_max_lift =
          std::max(e.box_max_lift, rollout.object_pos(i, 2) - rollout.object_pos(0, 2));
    }
  }
  e.pelvis_mean /= e.frames;
  e.joint_mean /= e.frames;
  e.hand_mean /= e.frames;
  if (e.has_box) {
    e.box_mean /= e.frames;
    e.box_final = rollout.object_pos.row(e.frames - 1).transpose();
    e.box_reference_final = reference.object_pos.row(start_frame + e.frames - 1).transpose();
    e.box_final_error = (e.box_final - e.box_reference_final).norm();
  }
  return e;
}

nlohmann::json EvalReport::ToJson() const {
  nlohmann::json j;
  j["task"] = task;
  j["tracker"] = tracker;
  if (box) {
    j["box"] = {{"size", {box->size.x(), box->size.y(), box->size.z()}},
                {"mass", box->mass},
                {"friction", box->friction}};
  }
  j["rollout"] = {{"start_frame", rollout.start_frame},
                  {"frames", rollout.frames},
                  {"reference_frames", rollout.reference_frames},
                  {"tracked_duration_s", rollout.tracked_duration},
                  {"completed", rollout.completed},
                  {"fell", rollout.fell},
                  {"reason", rollout.reason},
                  {"sim_error", sim::ToString(rollout.sim_status.error)},
                  {"max_saturated_joints", rollout.max_saturated},
                  {"wall_s", rollout.wall_s}};
  j["fitness"] = fitness::ToJson(fitness);
  j["achieved_goal"] =
      std::vector<double>(achieved_goal.data(), achieved_goal.data() + achieved_goal.size());
  if (!achieved_goal_error.empty()) j["achieved_goal_error"] = achieved_goal_error;
  j["errors"] = errors.ToJson();
  if (tracker_diagnostics.is_object() && !tracker_diagnostics.empty()) {
    j["tracker_diagnostics"] = tracker_diagnostics;
  }
  return j;
}

}  // namespace dart::tracking
