#include "dart/robot/robot_model.h"

#include <filesystem>
#include <vector>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/robot/mjcf_custom.h"

namespace dart::robot {
namespace {

int IdOf(const mjModel* m, mjtObj type, const std::string& name, const char* what,
         const std::string& source) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id >= 0) return id;
  std::vector<std::string> names;
  int count = 0;
  switch (type) {
    case mjOBJ_BODY:
      count = m->nbody;
      break;
    case mjOBJ_SITE:
      count = m->nsite;
      break;
    case mjOBJ_GEOM:
      count = m->ngeom;
      break;
    default:
      break;
  }
  for (int i = 0; i < count; ++i) {
    if (const char* n = mj_id2name(m, type, i)) names.emplace_back(n);
  }
  const std::string nearest = NearestName(name, names);
  if (nearest.empty()) Fail("{}: no {} named \"{}\"", source, what, name);
  Fail("{}: no {} named \"{}\" (did you mean \"{}\"?)", source, what, name, nearest);
}

}  // namespace

const std::array<std::string_view, 14>& TrackedBodyNames() {
  static const std::array<std::string_view, 14> kNames = {"pelvis",
                                                          "left_hip_roll_link",
                                                          "left_knee_link",
                                                          "left_ankle_roll_link",
                                                          "right_hip_roll_link",
                                                          "right_knee_link",
                                                          "right_ankle_roll_link",
                                                          "torso_link",
                                                          "left_shoulder_roll_link",
                                                          "left_elbow_link",
                                                          "left_wrist_yaw_link",
                                                          "right_shoulder_roll_link",
                                                          "right_elbow_link",
                                                          "right_wrist_yaw_link"};
  return kNames;
}

std::string DefaultModelPath() { return ConfigPath("robots/g1_29dof.xml").string(); }

RobotModel RobotModel::Load() { return Load(DefaultModelPath()); }

RobotModel RobotModel::Load(const std::string& path) {
  if (!std::filesystem::exists(path)) Fail("{}: robot model file not found", path);
  char error[1024] = "";
  mjModel* raw = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (!raw) Fail("{}: MuJoCo could not load the model: {}", path, error);
  return RobotModel(ModelPtr(raw), path);
}

RobotModel::RobotModel(ModelPtr model, std::string path)
    : model_(std::move(model)),
      path_(std::move(path)),
      joints_(JointTable::FromModel(model_.get(), path_)) {
  const mjModel* m = model_.get();
  base_joint_ = mj_name2id(m, mjOBJ_JOINT, "floating_base_joint");
  if (base_joint_ < 0 || m->jnt_type[base_joint_] != mjJNT_FREE) {
    Fail("{}: no free joint \"floating_base_joint\" (the pelvis)", path_);
  }
  bodies_.pelvis = BodyId("pelvis");
  bodies_.torso = BodyId("torso_link");
  bodies_.left_foot = BodyId("left_ankle_roll_link");
  bodies_.right_foot = BodyId("right_ankle_roll_link");
  bodies_.left_hand = BodyId("left_wrist_yaw_link");
  bodies_.right_hand = BodyId("right_wrist_yaw_link");
  sites_.imu_pelvis = SiteId("imu_in_pelvis");
  sites_.imu_torso = SiteId("imu_in_torso");
  sites_.left_foot = SiteId("left_foot");
  sites_.right_foot = SiteId("right_foot");
  sites_.left_palm = SiteId("left_palm");
  sites_.right_palm = SiteId("right_palm");
  for (std::string_view name : TrackedBodyNames()) BodyId(std::string(name));
  default_key_ = mj_name2id(m, mjOBJ_KEY, "default");
  if (default_key_ < 0) {
    const auto height = CustomNumeric(m, "default_base_height");
    if (!height || height->size() != 1) {
      Fail("{}: no keyframe \"default\" and no <custom><numeric name=\"default_base_height\">",
           path_);
    }
    default_base_height_ = height->front();
  }
}

int RobotModel::BodyId(const std::string& name) const {
  return IdOf(model_.get(), mjOBJ_BODY, name, "body", path_);
}
int RobotModel::SiteId(const std::string& name) const {
  return IdOf(model_.get(), mjOBJ_SITE, name, "site", path_);
}
int RobotModel::GeomId(const std::string& name) const {
  return IdOf(model_.get(), mjOBJ_GEOM, name, "geom", path_);
}

double RobotModel::TotalMass() const { return mj_getTotalmass(model_.get()); }

Eigen::VectorXd RobotModel::DefaultQpos() const {
  const mjModel* m = model_.get();
  if (default_key_ >= 0) {
    return Eigen::Map<const Eigen::VectorXd>(m->key_qpos + default_key_ * m->nq, m->nq);
  }
  Eigen::VectorXd qpos = Eigen::Map<const Eigen::VectorXd>(m->qpos0, m->nq);
  const int base = m->jnt_qposadr[base_joint_];
  qpos.segment<7>(base) << 0, 0, default_base_height_, 1, 0, 0, 0;
  for (const JointInfo& j : joints_) qpos[j.qpos_adr] = j.default_q;
  return qpos;
}

DataPtr RobotModel::MakeDefaultData() const {
  DataPtr data(mj_makeData(model_.get()));
  if (!data) Fail("{}: MuJoCo could not allocate mjData", path_);
  const Eigen::VectorXd qpos = DefaultQpos();
  mju_copy(data->qpos, qpos.data(), model_->nq);
  mj_forward(model_.get(), data.get());
  return data;
}

}  // namespace dart::robot
