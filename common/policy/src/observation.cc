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

ReferenceTrack::ReferenceTrack(const motion::Clip& clip, const sim::Scene& scene) {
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
  motion::Clip kinematic;
  kinematic.fps = clip.fps;
  kinematic.root_pos = clip.root_pos;
  kinematic.root_quat = clip.root_quat;
  kinematic.joint_pos = clip.joint_pos;
  motion::ComputeForwardKinematics(scene.model(), kinematic);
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

void BuildObservation(ObservationSet set, const ReferenceTrack& reference, int frame,
                      const sim::Scene& scene, std::span<const float> last_action,
                      std::span<float> out) {
  const int size = ObservationSize(set);
  if (static_cast<int>(out.size()) != size || static_cast<int>(last_action.size()) != kJoints) {
    Fail("policy: observation buffer of {} (expected {}), last action of {} (expected {})",
         out.size(), size, last_action.size(), kJoints);
  }
  const mjData* d = scene.data();
  const sim::SceneIds& ids = scene.ids();
  const int anchor = ids.bodies.torso;
  const Eigen::Vector3d robot_anchor_pos = scene.BodyPos(anchor);
  const Eigen::Matrix3d robot_anchor_rot = scene.BodyQuat(anchor).toRotationMatrix();
  const Eigen::Matrix3d to_anchor = robot_anchor_rot.transpose();
  const int r = ids.root_qpos, v = ids.root_dof;
  const Eigen::Quaterniond root_quat(d->qpos[r + 3], d->qpos[r + 4], d->qpos[r + 5],
                                     d->qpos[r + 6]);
  const Eigen::Matrix3d to_base = root_quat.normalized().toRotationMatrix().transpose();
  // MuJoCo's free joint: linear velocity in the world frame, angular in the body frame.
  const Eigen::Vector3d lin_world(d->qvel[v], d->qvel[v + 1], d->qvel[v + 2]);
  const Eigen::Vector3d ang_body(d->qvel[v + 3], d->qvel[v + 4], d->qvel[v + 5]);
  const sim::JointVector q = scene.pd().JointPositions(d);
  const sim::JointVector dq = scene.pd().JointVelocities(d);
  const robot::JointTable& joints = scene.joints();

  Writer w(out);
  w.PutAll(reference.q(frame));
  w.PutAll(reference.dq(frame));
  const Eigen::Vector3d ref_pos_b = to_anchor * (reference.anchor_pos(frame) - robot_anchor_pos);
  if (set != ObservationSet::kNoStateEstimation) w.PutAll(ref_pos_b);
  w.Put6D(to_anchor * reference.anchor_quat(frame).toRotationMatrix());
  if (set != ObservationSet::kNoStateEstimation) w.PutAll(to_base * lin_world);
  w.PutAll(ang_body);
  for (int j = 0; j < kJoints; ++j) w.Put(q[j] - joints[j].default_q);
  w.PutAll(dq);
  for (float a : last_action) w.Put(a);
  if (set == ObservationSet::kHorizon) {
    for (int k = 1; k <= kHorizonSteps; ++k) {
      w.PutAll(reference.q(frame + k));
      w.PutAll(to_anchor * (reference.anchor_pos(frame + k) - robot_anchor_pos));
      w.Put6D(to_anchor * reference.anchor_quat(frame + k).toRotationMatrix());
    }
    if (scene.has_box()) {
      const Eigen::Vector3d box_pos = scene.BodyPos(ids.box_body);
      w.PutAll(to_anchor * (box_pos - robot_anchor_pos));
      w.Put6D(to_anchor * scene.BodyQuat(ids.box_body).toRotationMatrix());
    } else {
      for (int i = 0; i < 9; ++i) w.Put(0.0);
    }
  }
  if (w.written() != size) {
    Fail("policy: wrote {} observation values, expected {} (a bug)", w.written(), size);
  }
}

}  // namespace dart::policy
