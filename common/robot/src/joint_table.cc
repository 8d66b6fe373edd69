#include "dart/robot/joint_table.h"

#include <cmath>
#include <numbers>

#include "dart/core/error.h"
#include "dart/robot/mjcf_custom.h"

namespace dart::robot {

const std::array<std::string_view, kNumJoints>& CanonicalJointNames() { return kJointNames; }

JointTable JointTable::FromModel(const mjModel* m, const std::string& source) {
  if (m->nu != kNumJoints) {
    Fail("{}: expected {} actuators (one per G1 joint), found {}", source, kNumJoints, m->nu);
  }
  const auto velocity = CustomNumeric(m, "velocity_limit");
  if (!velocity || static_cast<int>(velocity->size()) != kNumJoints) {
    Fail("{}: <custom><numeric name=\"velocity_limit\"> with {} values is missing or has {}",
         source, kNumJoints, velocity ? velocity->size() : 0);
  }
  const auto classes_text = CustomText(m, "motor_class");
  const std::vector<std::string> classes =
      classes_text ? SplitWords(*classes_text) : std::vector<std::string>{};
  if (static_cast<int>(classes.size()) != kNumJoints) {
    Fail("{}: <custom><text name=\"motor_class\"> must list {} motor classes, found {}", source,
         kNumJoints, classes.size());
  }
  // The default pose: keyframe "default" where the file has one (g1_29dof.xml), otherwise the
  // numeric default_joint_pos (g1_29dof_robot.xml included by a scene without that key).
  const int key = mj_name2id(m, mjOBJ_KEY, "default");
  const auto default_pos = CustomNumeric(m, "default_joint_pos");
  if (key < 0 && (!default_pos || static_cast<int>(default_pos->size()) != kNumJoints)) {
    Fail(
        "{}: no <keyframe><key name=\"default\"> and no <custom><numeric "
        "name=\"default_joint_pos\"> with {} values (the default pose)",
        source, kNumJoints);
  }

  const double w = 2.0 * std::numbers::pi * kNaturalFrequencyHz;
  JointTable table;
  for (int i = 0; i < kNumJoints; ++i) {
    const std::string expected(CanonicalJointNames()[static_cast<size_t>(i)]);
    const char* actuator_name = mj_id2name(m, mjOBJ_ACTUATOR, i);
    const std::string name = actuator_name ? actuator_name : "";
    if (name != expected) {
      Fail("{}: actuator {} is \"{}\", expected \"{}\" (the canonical G1 joint order)", source, i,
           name, expected);
    }
    if (m->actuator_trntype[i] != mjTRN_JOINT) {
      Fail("{}: actuator {} does not drive a joint", source, name);
    }
    const int j = m->actuator_trnid[2 * i];
    const char* joint_name = mj_id2name(m, mjOBJ_JOINT, j);
    if (m->jnt_type[j] != mjJNT_HINGE || !joint_name || name != joint_name) {
      Fail("{}: actuator {} must drive the hinge joint of the same name", source, name);
    }
    if (!m->jnt_limited[j]) Fail("{}: joint {} has no range", source, name);
    if (!m->actuator_ctrllimited[i] ||
        m->actuator_ctrlrange[2 * i] != -m->actuator_ctrlrange[2 * i + 1]) {
      Fail("{}: actuator {} needs a symmetric ctrlrange (+-effort)", source, name);
    }
    if (m->actuator_gear[6 * i] != 1.0) Fail("{}: actuator {} must have gear 1", source, name);

    JointInfo info;
    info.name = name;
    info.index = i;
    info.joint_id = j;
    info.qpos_adr = m->jnt_qposadr[j];
    info.dof_adr = m->jnt_dofadr[j];
    info.actuator_id = i;
    info.lower = m->jnt_range[2 * j];
    info.upper = m->jnt_range[2 * j + 1];
    info.effort = m->actuator_ctrlrange[2 * i + 1];
    info.velocity = (*velocity)[static_cast<size_t>(i)];
    info.armature = m->dof_armature[info.dof_adr];
    if (info.armature <= 0.0) Fail("{}: joint {} has no armature", source, name);
    info.kp = info.armature * w * w;
    info.kd = 2.0 * kDampingRatio * info.armature * w;
    info.default_q = key >= 0 ? m->key_qpos[key * m->nq + info.qpos_adr]
                              : (*default_pos)[static_cast<size_t>(i)];
    info.motor_class = classes[static_cast<size_t>(i)];
    table.joints_.push_back(info);
  }
  return table;
}

std::optional<int> JointTable::Find(const std::string& name) const {
  for (const JointInfo& j : joints_) {
    if (j.name == name) return j.index;
  }
  return std::nullopt;
}

int JointTable::IndexOf(const std::string& name) const {
  if (const auto i = Find(name)) return *i;
  const std::string nearest = NearestName(name, Names());
  if (nearest.empty()) Fail("unknown G1 joint \"{}\"", name);
  Fail("unknown G1 joint \"{}\" (did you mean \"{}\"?)", name, nearest);
}

std::vector<std::string> JointTable::Names() const {
  std::vector<std::string> names;
  for (const JointInfo& j : joints_) names.push_back(j.name);
  return names;
}

namespace {
template <typename F>
Eigen::VectorXd Column(const std::vector<JointInfo>& joints, F field) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(joints.size()));
  for (size_t i = 0; i < joints.size(); ++i) v[static_cast<Eigen::Index>(i)] = field(joints[i]);
  return v;
}
}  // namespace

Eigen::VectorXd JointTable::DefaultQ() const {
  return Column(joints_, [](const JointInfo& j) { return j.default_q; });
}
Eigen::VectorXd JointTable::Kp() const {
  return Column(joints_, [](const JointInfo& j) { return j.kp; });
}
Eigen::VectorXd JointTable::Kd() const {
  return Column(joints_, [](const JointInfo& j) { return j.kd; });
}
Eigen::VectorXd JointTable::Effort() const {
  return Column(joints_, [](const JointInfo& j) { return j.effort; });
}
Eigen::VectorXd JointTable::Lower() const {
  return Column(joints_, [](const JointInfo& j) { return j.lower; });
}
Eigen::VectorXd JointTable::Upper() const {
  return Column(joints_, [](const JointInfo& j) { return j.upper; });
}
Eigen::VectorXd JointTable::ActionScale() const {
  return Column(joints_, [](const JointInfo& j) { return j.ActionScale(); });
}

}  // namespace dart::robot
