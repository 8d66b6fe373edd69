// The G1 MuJoCo model (configs/robots/g1_29dof.xml by default, or a scene that includes
// g1_29dof_robot.xml): owns the compiled mjModel and gives the joint table and the ids of the
// bodies and sites every other part of dart refers to.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <string_view>

#include "dart/robot/joint_table.h"

namespace dart::robot {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Bodies the rest of the pipeline uses (feet = ankle roll links, hands = wrist yaw links).
struct BodyIds {
  int pelvis = -1;
  int torso = -1;
  int left_foot = -1;
  int right_foot = -1;
  int left_hand = -1;
  int right_hand = -1;
};

struct SiteIds {
  int imu_pelvis = -1;
  int imu_torso = -1;
  int left_foot = -1;  // sole centre
  int right_foot = -1;
  int left_palm = -1;
  int right_palm = -1;
};

// The 14 bodies BeyondMimic tracks (facts.md), in its order; the anchor is torso_link.
const std::array<std::string_view, 14>& TrackedBodyNames();

// The model file used when none is given: dart::ConfigPath("robots/g1_29dof.xml").
std::string DefaultModelPath();

class RobotModel {
 public:
  // Loads and compiles an MJCF file. Throws dart::Error naming the file and quoting MuJoCo's
  // error when it does not load, or when it is not a G1 model this project can drive.
  static RobotModel Load();
  static RobotModel Load(const std::string& path);

  const mjModel* model() const { return model_.get(); }
  const std::string& path() const { return path_; }
  const JointTable& joints() const { return joints_; }
  const BodyIds& bodies() const { return bodies_; }
  const SiteIds& sites() const { return sites_; }

  // Ids by name; throw dart::Error naming the nearest valid name.
  int BodyId(const std::string& name) const;
  int SiteId(const std::string& name) const;
  int GeomId(const std::string& name) const;

  // Sum of all body masses (kg).
  double TotalMass() const;
  // The pelvis free joint ("floating_base_joint") and its qpos address.
  int BaseJoint() const { return base_joint_; }
  int BaseQposAdr() const { return model_->jnt_qposadr[base_joint_]; }
  // Index of keyframe "default", -1 if the file has none (a scene including the robot file).
  int DefaultKey() const { return default_key_; }
  // The full qpos (size nq) of the default pose: keyframe "default" if there is one, otherwise
  // qpos0 with the pelvis at default_base_height, upright, and the joints at their defaults.
  Eigen::VectorXd DefaultQpos() const;
  // New mjData at DefaultQpos(), forwarded (positions, contacts).
  DataPtr MakeDefaultData() const;

 private:
  RobotModel(ModelPtr model, std::string path);

  ModelPtr model_;
  std::string path_;
  JointTable joints_;
  BodyIds bodies_;
  SiteIds sites_;
  int default_key_ = -1;
  int base_joint_ = -1;               // the pelvis free joint
  double default_base_height_ = 0.0;  // used only without keyframe "default"
};

}  // namespace dart::robot
