#include "dart/motion/forward_kinematics.h"

#include <array>
#include <limits>

#include "dart/core/error.h"
#include "dart/motion/finite_difference.h"
#include "dart/motion/g1_joints.h"

namespace dart::motion {
namespace {

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

int FreeJoint(const mjModel* m) {
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_FREE) return j;
  }
  Fail("MuJoCo model has no free joint: cannot place the robot's root");
}

// The qpos address of each G1 joint in our order.
std::array<int, kG1NumJoints> JointAddresses(const mjModel* m) {
  std::array<int, kG1NumJoints> adr{};
  for (int i = 0; i < kG1NumJoints; ++i) {
    const std::string name(kG1JointNames[i]);
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (id < 0) Fail("MuJoCo model has no joint named '{}'", name);
    if (m->jnt_type[id] != mjJNT_HINGE && m->jnt_type[id] != mjJNT_SLIDE) {
      Fail("MuJoCo model: joint '{}' is not a 1-DoF joint", name);
    }
    adr[i] = m->jnt_qposadr[id];
  }
  return adr;
}

std::vector<int> RobotBodies(const mjModel* m) {
  const int root = m->jnt_bodyid[FreeJoint(m)];
  std::vector<int> bodies;
  for (int b = 1; b < m->nbody; ++b) {
    // A body belongs to the robot if its parent chain reaches the root body.
    int p = b;
    while (p != 0 && p != root) p = m->body_parentid[p];
    if (p == root) bodies.push_back(b);
  }
  return bodies;
}

}  // namespace

MjModelPtr LoadMjModel(const std::filesystem::path& xml) {
  if (!std::filesystem::exists(xml)) Fail("{}: MuJoCo model file not found", xml.string());
  std::array<char, 1000> error{};
  MjModelPtr model(
      mj_loadXML(xml.string().c_str(), nullptr, error.data(), static_cast<int>(error.size())));
  if (!model) Fail("{}: MuJoCo cannot load the model: {}", xml.string(), error.data());
  return model;
}

std::vector<std::string> RobotBodyNames(const mjModel* model) {
  std::vector<std::string> names;
  for (const int b : RobotBodies(model)) {
    const char* name = mj_id2name(model, mjOBJ_BODY, b);
    names.push_back(name ? name : "body" + std::to_string(b));
  }
  return names;
}

FramePoser::FramePoser(const mjModel* model)
    : model_(model), free_adr_(model->jnt_qposadr[FreeJoint(model)]) {
  const std::array<int, kG1NumJoints> adr = JointAddresses(model);
  joint_adr_.assign(adr.begin(), adr.end());
}

void FramePoser::Pose(const Clip& clip, int f, mjData* data) const {
  mju_copy(data->qpos, model_->qpos0, model_->nq);
  for (int k = 0; k < 3; ++k) data->qpos[free_adr_ + k] = clip.root_pos(f, k);
  for (int k = 0; k < 4; ++k) data->qpos[free_adr_ + 3 + k] = clip.root_quat(f, k);
  for (int i = 0; i < kG1NumJoints; ++i) data->qpos[joint_adr_[i]] = clip.joint_pos(f, i);
}

void ComputeForwardKinematics(const mjModel* model, Clip& clip) {
  const FramePoser poser(model);
  const std::vector<int> bodies = RobotBodies(model);
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model));
  if (!data) Fail("MuJoCo: cannot allocate mjData");

  const int t = clip.frames();
  const auto nb = static_cast<Eigen::Index>(bodies.size());
  clip.body_names = RobotBodyNames(model);
  clip.body_pos_w.resize(t, 3 * nb);
  clip.body_quat_w.resize(t, 4 * nb);
  for (int f = 0; f < t; ++f) {
    poser.Pose(clip, f, data.get());
    mj_kinematics(model, data.get());
    for (Eigen::Index k = 0; k < nb; ++k) {
      const int b = bodies[static_cast<size_t>(k)];
      for (int c = 0; c < 3; ++c) clip.body_pos_w(f, 3 * k + c) = data->xpos[3 * b + c];
      for (int c = 0; c < 4; ++c) clip.body_quat_w(f, 4 * k + c) = data->xquat[4 * b + c];
    }
  }
  clip.body_lin_vel_w = Differentiate(clip.body_pos_w, clip.fps);
  clip.body_ang_vel_w = AngularVelocities(clip.body_quat_w, clip.fps);
}

JointLimits G1JointLimits(const mjModel* model) {
  JointLimits limits;
  limits.lower.setConstant(kG1NumJoints, -std::numeric_limits<double>::infinity());
  limits.upper.setConstant(kG1NumJoints, std::numeric_limits<double>::infinity());
  for (int i = 0; i < kG1NumJoints; ++i) {
    const std::string name(kG1JointNames[i]);
    const int id = mj_name2id(model, mjOBJ_JOINT, name.c_str());
    if (id < 0) Fail("MuJoCo model has no joint named '{}'", name);
    if (model->jnt_limited[id]) {
      limits.lower[i] = model->jnt_range[2 * id];
      limits.upper[i] = model->jnt_range[2 * id + 1];
    }
  }
  return limits;
}

Clip ModelBodies(const mjModel* model, const Clip& clip) {
  Clip out;
  out.fps = clip.fps;
  out.root_pos = clip.root_pos;
  out.root_quat = clip.root_quat;
  out.joint_pos = clip.joint_pos;
  ComputeForwardKinematics(model, out);
  return out;
}

}  // namespace dart::motion
