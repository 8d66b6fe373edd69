// Independent forward kinematics for the IK tests: a fresh mjData and mj_kinematics, so the
// checks do not go through the solver's own scratch data.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>

#include "dart/robot/robot_model.h"

namespace dart::kinematics::ik_test {

class Fk {
 public:
  explicit Fk(const robot::RobotModel& robot)
      : m_(robot.model()), d_(mj_makeData(robot.model())), pelvis_(robot.bodies().pelvis) {}

  void Set(const Eigen::VectorXd& q) {
    std::copy(q.data(), q.data() + m_->nq, d_->qpos);
    mj_kinematics(m_, d_.get());
    mj_comPos(m_, d_.get());
  }
  Eigen::Vector3d SitePos(int site) const { return Eigen::Vector3d(d_->site_xpos + 3 * site); }
  Eigen::Matrix3d SiteRot(int site) const {
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->site_xmat + 9 * site);
  }
  Eigen::Vector3d BodyPos(int body) const { return Eigen::Vector3d(d_->xpos + 3 * body); }
  Eigen::Matrix3d BodyRot(int body) const {
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->xmat + 9 * body);
  }
  Eigen::Vector3d Com() const { return Eigen::Vector3d(d_->subtree_com + 3 * pelvis_); }

 private:
  const mjModel* m_;
  robot::DataPtr d_;
  int pelvis_;
};

// Angle between two rotations (rad).
inline double RotationError(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace dart::kinematics::ik_test
