// The MuJoCo scene every evaluator simulates: the G1 of configs/robots/g1_29dof_robot.xml (robot,
// floor, light; no keyframe) plus an optional free box. The scene text and the robot file are
// loaded from a MuJoCo virtual file system (mjVFS), so nothing is written to disk and the
// <include> resolves by name. dt 0.005, implicit integrator (the robot file's <option>).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dart/core/config.h"
#include "dart/motion/clip.h"
#include "dart/robot/joint_table.h"
#include "dart/robot/robot_model.h"
#include "dart/sim/pd_control.h"
#include "dart/sim/sim_error.h"

namespace dart::sim {

struct SceneOptions {
  std::string robot_file;  // empty: dart::ConfigPath("robots/g1_29dof_robot.xml")
  bool with_box = true;
  // Full edge lengths (m). The demo's 0.471 x 0.459 x 0.408 m box intersects the G1 at the
  // demo's box pose (torso >= 9 cm inside: the retargeted robot holds a box too big for it,
  // facts.md); 0.32 x 0.30 x 0.30 m at the same centre leaves 2-3 cm of hand penetration.
  Eigen::Vector3d box_size{0.32, 0.30, 0.30};
  double box_mass = 2.0;      // kg
  double box_friction = 0.8;  // sliding; torsional 0.005, rolling 0.0001
  int box_condim = 4;
  // Where the box rests when a state has no object pose: 1 m in front of the robot, on the floor.
  Eigen::Vector3d box_pos{1.0, 0.0, 0.15};
  double timestep = 0.005;  // s, physics step
  int decimation = 4;       // physics steps per control step (50 Hz)
  // Step() reports kExploding beyond these.
  double max_qvel = 1e3;  // rad/s or m/s
  double max_qacc = 1e6;  // rad/s^2 or m/s^2

  // Reads the optional keys robot_file, with_box, box_size [x, y, z], box_mass, box_friction,
  // box_condim, box_pos, timestep, decimation, max_qvel, max_qacc of a section over `defaults`.
  static SceneOptions FromConfig(const Config& section, const SceneOptions& defaults);
  static SceneOptions FromConfig(const Config& section);
};

// What a geom is, for contact queries.
enum class GeomRole : uint8_t {
  kOther,
  kFloor,
  kBox,
  kLeftHand,  // collision geoms of left_wrist_pitch_link and left_wrist_yaw_link
  kRightHand,
  kLeftFoot,  // collision geoms of left_ankle_roll_link
  kRightFoot,
  kRobotOther  // any other robot geom
};

struct SceneIds {
  robot::BodyIds bodies;  // pelvis, torso, feet (ankle roll), hands (wrist yaw)
  int floor_geom = -1;
  int left_foot_geom = -1;  // the sole boxes
  int right_foot_geom = -1;
  int left_hand_geom = -1;  // the hand boxes (the wrist capsules also count as hand, GeomRole)
  int right_hand_geom = -1;
  int box_body = -1;  // -1 without a box
  int box_geom = -1;
  int root_joint = -1;
  int root_qpos = -1;  // qpos address of the pelvis free joint (7 values)
  int root_dof = -1;   // qvel address (6 values)
  int box_qpos = -1;
  int box_dof = -1;
};

// The result of a control step.
struct StepResult {
  SimStatus status;
  int physics_steps = 0;  // taken in this call
  int saturated_max = 0;  // most joints clamped at +-effort in any physics step
  // Robot-box contacts made in any physics step of the call (left hand, right hand, left foot,
  // right foot): a fast kick touches the box and is gone again between two control steps.
  std::array<bool, 4> box_touched{};
};

class Scene {
 public:
  // Builds and compiles the scene. Throws dart::Error naming the robot file and quoting MuJoCo's
  // error when it does not load, or for options out of range.
  explicit Scene(const SceneOptions& options = {});

  const mjModel* model() const { return model_.get(); }
  mjModel* mutable_model() { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  mjData* mutable_data() { return data_.get(); }
  const SceneOptions& options() const { return options_; }
  const robot::JointTable& joints() const { return joints_; }
  const SceneIds& ids() const { return ids_; }
  bool has_box() const { return ids_.box_body >= 0; }
  GeomRole role(int geom) const { return roles_[static_cast<size_t>(geom)]; }
  const std::string& source() const { return source_; }
  // The scene text given to MuJoCo (for debugging and for writing it out).
  const std::string& xml() const { return xml_; }

  // Ids by name; throw dart::Error naming the nearest valid name.
  int BodyId(const std::string& name) const;
  int GeomId(const std::string& name) const;

  // The default pose (robot file numerics: pelvis at default_base_height, joints at their
  // defaults; the box at options().box_pos), zero velocity, forwarded. Clears the error state.
  void ResetToDefault();
  // Sets qpos to frame `frame` of `clip` (root, 29 joints, and the box from object_pos/quat when
  // both clip and scene have one) and qvel by central differences of the clip (one-sided at the
  // ends), in MuJoCo's free-joint convention: linear velocity in the world frame, angular velocity
  // in the body frame; a box lying on the floor at `frame` (its lowest corner within 1 cm of it)
  // starts at rest. Then mj_forward. Clears the error state; the time becomes frame / fps.
  // Throws dart::Error for a frame out of range or a clip of the wrong shape.
  void SetState(const motion::Clip& clip, int frame);

  // Places the box (zero velocity) and runs mj_forward. Throws dart::Error without a box.
  void SetBoxPose(const Eigen::Vector3d& pos,
                  const Eigen::Quaterniond& quat = Eigen::Quaterniond::Identity());

  // Runs options().decimation physics steps, applying the PD command before each. After an error
  // the scene stops stepping (returns the same status) until ResetToDefault or SetState.
  StepResult Step(const PdCommand& command);
  // One physics step with the command (what Step repeats; unlike Step it does not validate the
  // command, which Step does once per control step).
  SimStatus PhysicsStep(const PdCommand& command);
  const SimStatus& status() const { return status_; }

  const PdController& pd() const { return pd_; }
  double time() const { return data_->time; }
  double control_dt() const { return options_.timestep * options_.decimation; }

  // World pose of a body (after mj_forward / a step).
  Eigen::Vector3d BodyPos(int body) const;
  Eigen::Quaterniond BodyQuat(int body) const;

 private:
  SimStatus CheckState(const char* when) const;
  void ClearStatus();

  SceneOptions options_;
  std::string source_;  // the robot file, for error messages
  std::string xml_;
  robot::ModelPtr model_;
  robot::DataPtr data_;
  robot::JointTable joints_;
  SceneIds ids_;
  std::vector<GeomRole> roles_;
  PdController pd_;
  SimStatus status_;
  Eigen::VectorXd default_qpos_;
  std::array<int, 3> bad_warnings_{};  // mjWARN_BADQPOS/QVEL/QACC counts seen so far
};

// The scene XML text for `options` that includes `robot_file_name` (the VFS name).
std::string SceneXml(const SceneOptions& options, const std::string& robot_file_name);

}  // namespace dart::sim
