// Body poses of a clip through MuJoCo's kinematics, for any model whose joints carry the G1
// names (free joint first). Velocities come from central finite differences in the world frame.
#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dart/motion/clip.h"

namespace dart::motion {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;

// Loads an MJCF file; throws dart::Error with the file and MuJoCo's message.
MjModelPtr LoadMjModel(const std::filesystem::path& xml);

// The bodies ForwardKinematics reports: the free-jointed root body (the pelvis) and everything
// below it, in model order, so body 0 is the pelvis as BeyondMimic expects.
std::vector<std::string> RobotBodyNames(const mjModel* model);

// Writes a clip frame (root position and quaternion, the 29 G1 joints; everything else qpos0)
// into an mjData's qpos. Throws dart::Error at construction if the model lacks a free joint or
// one of the G1 joints.
class FramePoser {
 public:
  explicit FramePoser(const mjModel* model);
  void Pose(const Clip& clip, int frame, mjData* data) const;

 private:
  const mjModel* model_;
  int free_adr_ = 0;
  std::vector<int> joint_adr_;
};

// Replaces clip.body_names / body_pos_w / body_quat_w / body_lin_vel_w / body_ang_vel_w with the
// model's robot bodies at every frame. Throws dart::Error if the model lacks a free joint or one
// of the 29 G1 joints.
void ComputeForwardKinematics(const mjModel* model, Clip& clip);

// A clip of `clip`'s frame rate, root and joints only, with the bodies of `model` by forward
// kinematics: the body states as *this* model places them, never a file's stored bodies (an
// imported clip's may come from another model; the shared demo's torso sits ~1 cm from ours).
Clip ModelBodies(const mjModel* model, const Clip& clip);

// Lower/upper limits of the 29 G1 joints in kG1JointNames order from jnt_range; +-inf where the
// model leaves a joint unlimited. Throws if a joint is missing.
struct JointLimits {
  Eigen::VectorXd lower, upper;
};
JointLimits G1JointLimits(const mjModel* model);

}  // namespace dart::motion
