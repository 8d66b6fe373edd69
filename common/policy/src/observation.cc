#include "dart/policy/observation.h"

#include <algorithm>

#include "dart/core/error.h"
#include "dart/motion/finite_difference.h"
#include "dart/motion/forward_kinematics.h"

namespace dart::policy {
namespace {

constexpr int kJoints = sim::kNumJoints;

// Writes values into out at *at, advancing it.
class Writer {
 public:
  explicit Writer(std::span<float> out) : out_(out) {}
  void Put(double v) { out_[static_cast<size_t>(at_++)] = static_cast<float>(v); }
  template <typename Vec>
  void PutAll(const Vec& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) Put(v[i]);
  }
  void Put6D(const Eigen::Matrix3d& r) {
    double six[6];
    Rotation6D(r, six);
    for (double v : six) Put(v);
  }
  int written() const { return at_; }

 private:
  std::span<float> out_;
  int at_ = 0;
};

}  // namespace

const char* ToString(ObservationSet set) {
  switch (set) {
    case ObservationSet::kBeyondMimic:
      return "beyondmimic";
    case ObservationSet::kNoStateEstimation:
      return "no_state_estimation";
    case ObservationSet::kHorizon:
      return "horizon";
  }
  return "?";
}

ObservationSet ParseObservationSet(const std::string& name, const std::string& what) {
  for (ObservationSet s : {ObservationSet::kBeyondMimic, ObservationSet::kNoStateEstimation,
                           ObservationSet::kHorizon}) {
    if (name == ToString(s)) return s;
  }
  Fail("{}: observation set '{}': expected beyondmimic, no_state_estimation or horizon", what,
       name);
}

std::vector<ObservationTerm> ObservationTerms(ObservationSet set) {
  std::vector<ObservationTerm> terms = {{"command", 2 * kJoints}};
  if (set != ObservationSet::kNoStateEstimation) terms.push_back({"motion_anchor_pos_b", 3});
  terms.push_back({"motion_anchor_ori_b", 6});
  if (set != ObservationSet::kNoStateEstimation) terms.push_back({"base_lin_vel", 3});
  terms.push_back({"base_ang_vel", 3});
  terms.push_back({"joint_pos", kJoints});
  terms.push_back({"joint_vel", kJoints});
  terms.push_back({"actions", kJoints});
  if (set == ObservationSet::kHorizon) {
    terms.push_back({"reference_horizon", kHorizonSteps * (kJoints + 9)});
    terms.push_back({"object_pose_b", 9});
  }
  return terms;
}

int ObservationSize(ObservationSet set) {
  int n = 0;
  for (const auto& t : ObservationTerms(set)) n += t.size;
  return n;
}

void Rotation6D(const Eigen::Matrix3d& r, double* out6) {
  for (Eigen::Index row = 0; row < 3; ++row) {
    out6[2 * row] = r(row, 0);
    out6[2 * row + 1] = r(row, 1);
  }
}

ReferenceTrack::ReferenceTrack(const motion::Clip& clip, const sim::Scene& scene)
    : ReferenceTrack(clip, scene.model()) {}

ReferenceTrack::ReferenceTrack(const motion::Clip& clip, const mjModel* model) {
  if (clip.frames() < 1) Fail("policy: the reference has no frames");
  if (clip.joint_pos.cols() != kJoints) {
    Fail("policy: the reference has {} joints, expected {}", clip.joint_pos.cols(), kJoints);
  }
  q_ = clip.joint_pos;
  dq_ = clip.frames() > 1 ? motion::Differentiate(clip.joint_pos, clip.fps)
                          : motion::RowMatrix::Zero(1, kJoints);
  // The anchor by forward kinematics on the scene's own model, never the clip's stored bodies:
  // an imported clip's bodies may come from another model (the shared demo's torso sits ~1 cm
  // from ours), and the robot's anchor is measured in this model.
  const motion::Clip kinematic = motion::ModelBodies(model, clip);
  const int b = kinematic.BodyIndex(kAnchorBody);
  if (b < 0) Fail("policy: the model has no body '{}'", kAnchorBody);
  const int n = clip.frames();
  anchor_pos_.resize(n, 3);
  anchor_quat_.resize(n, 4);
  for (int t = 0; t < n; ++t) {
    anchor_pos_.row(t) = kinematic.BodyPos(t, b).transpose();
    motion::QuatToWxyz(kinematic.BodyQuat(t, b), anchor_quat_.row(t).data());
  }
}

int ReferenceTrack::Clamp(int t) const { return std::clamp(t, 0, frames() - 1); }

Eigen::Quaterniond ReferenceTrack::anchor_quat(int t) const {
  return motion::QuatFromWxyz(anchor_quat_.row(Clamp(t)).data());
}

void ReferenceTrack::RotateYaw(double yaw) {
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  for (Eigen::Index t = 0; t < anchor_pos_.rows(); ++t) {
    anchor_pos_.row(t) = (turn * Eigen::Vector3d(anchor_pos_.row(t).transpose())).transpose();
    motion::QuatToWxyz(turn * motion::QuatFromWxyz(anchor_quat_.row(t).data()),
                       anchor_quat_.row(t).data());
  }
}

RobotSnapshot Snapshot(const sim::Scene& scene) {
  const mjData* d = scene.data();
  const sim::SceneIds& ids = scene.ids();
  RobotSnapshot s;
  s.anchor_pos = scene.BodyPos(ids.bodies.torso);
  s.anchor_quat = scene.BodyQuat(ids.bodies.torso);
  const int r = ids.root_qpos, v = ids.root_dof;
  const Eigen::Quaterniond root_quat(d->qpos[r + 3], d->qpos[r + 4], d->qpos[r + 5],
                                     d->qpos[r + 6]);
  // MuJoCo's free joint: linear velocity in the world frame, angular in the body frame.
  s.base_lin_vel = root_quat.normalized().toRotationMatrix().transpose() *
                   Eigen::Vector3d(d->qvel[v], d->qvel[v + 1], d->qvel[v + 2]);
  s.base_ang_vel = Eigen::Vector3d(d->qvel[v + 3], d->qvel[v + 4], d->qvel[v + 5]);
  s.q = scene.pd().JointPositions(d);
  s.dq = scene.pd().JointVelocities(d);
  if (scene.has_box()) {
    s.has_box = true;
    s.box_pos = scene.BodyPos(ids.box_body);
    s.box_quat = scene.BodyQuat(ids.box_body);
  }
  return s;
}

void BuildObservation(ObservationSet set, const ReferenceTrack& reference, int frame,
                      const sim::Scene& scene, std::span<const float> last_action,
                      std::span<float> out) {
  sim::JointVector default_q;
  for (int j = 0; j < kJoints; ++j) default_q[j] = scene.joints()[j].default_q;
  BuildObservation(set, reference, frame, Snapshot(scene), default_q, last_action, out);
}

void BuildObservation(ObservationSet set, const ReferenceTrack& reference, int frame,
                      const RobotSnapshot& robot, const sim::JointVector& default_q,
                      std::span<const float> last_action, std::span<float> out) {
  const int size = ObservationSize(set);
  if (static_cast<int>(out.size()) != size || static_cast<int>(last_action.size()) != kJoints) {
    Fail("policy: observation buffer of {} (expected {}), last action of {} (expected {})",
         out.size(), size, last_action.size(), kJoints);
  }
  const Eigen::Vector3d& robot_anchor_pos = robot.anchor_pos;
  const Eigen::Matrix3d to_anchor = robot.anchor_quat.normalized().toRotationMatrix().transpose();

  Writer w(out);
  w.PutAll(reference.q(frame));
  w.PutAll(reference.dq(frame));
  const Eigen::Vector3d ref_pos_b = to_anchor * (reference.anchor_pos(frame) - robot_anchor_pos);
  if (set != ObservationSet::kNoStateEstimation) w.PutAll(ref_pos_b);
  w.Put6D(to_anchor * reference.anchor_quat(frame).toRotationMatrix());
  if (set != ObservationSet::kNoStateEstimation) w.PutAll(robot.base_lin_vel);
  w.PutAll(robot.base_ang_vel);
  for (int j = 0; j < kJoints; ++j) w.Put(robot.q[j] - default_q[j]);
  w.PutAll(robot.dq);
  for (float a : last_action) w.Put(a);
  if (set == ObservationSet::kHorizon) {
    for (int k = 1; k <= kHorizonSteps; ++k) {
      w.PutAll(reference.q(frame + k));
      w.PutAll(to_anchor * (reference.anchor_pos(frame + k) - robot_anchor_pos));
      w.Put6D(to_anchor * reference.anchor_quat(frame + k).toRotationMatrix());
    }
    if (robot.has_box) {
      w.PutAll(to_anchor * (robot.box_pos - robot_anchor_pos));
      w.Put6D(to_anchor * robot.box_quat.normalized().toRotationMatrix());
    } else {
      for (int i = 0; i < 9; ++i) w.Put(0.0);
    }
  }
  if (w.written() != size) {
    Fail("policy: wrote {} observation values, expected {} (a bug)", w.written(), size);
  }
}

}  // namespace dart::policy
