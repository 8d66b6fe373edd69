#include "dart/control/whole_body_controller.h"

#include <algorithm>
#include <cmath>

#include "dart/balance/support_polygon.h"
#include "dart/core/error.h"

namespace dart::control {
namespace {

int RequireId(const mjModel* m, mjtObj type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) Fail("whole-body controller: the model has no {} '{}'", mju_type2Str(type), name);
  return id;
}

Eigen::Matrix3d BodyRotation(const mjData* d, int body) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = d->xmat[9 * body + 3 * i + j];
  }
  return r;
}

Eigen::Vector3d BodyPos(const mjData* d, int body) {
  return {d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]};
}

// Rotation vector of q (log map), the shortest way.
Eigen::Vector3d Log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() *= -1.0;
  const Eigen::AngleAxisd aa(q);
  return aa.angle() * aa.axis();
}

}  // namespace

WbcOptions WbcOptions::FromConfig(const Config& section) {
  WbcOptions o;
  const Range gain = Range::Between(0, 1e4);
  o.com_kp = section.GetDouble("com_kp", o.com_kp, gain);
  o.com_kd = section.GetDouble("com_kd", o.com_kd, gain);
  o.com_kp_z = section.GetDouble("com_kp_z", o.com_kp_z, gain);
  o.com_kd_z = section.GetDouble("com_kd_z", o.com_kd_z, gain);
  o.rot_kp = section.GetDouble("rot_kp", o.rot_kp, gain);
  o.rot_kd = section.GetDouble("rot_kd", o.rot_kd, gain);
  o.cp_kp = section.GetDouble("cp_kp", o.cp_kp, Range::Between(-1, 100));
  o.support_margin = section.GetDouble("support_margin", o.support_margin, Range::Between(0, 0.1));
  o.clamp_zmp = section.GetBool("clamp_zmp", o.clamp_zmp);
  o.max_linear_acc =
      section.GetDouble("max_linear_acc", o.max_linear_acc, Range::Between(0.1, 1e4));
  o.max_angular_acc =
      section.GetDouble("max_angular_acc", o.max_angular_acc, Range::Between(0.1, 1e4));
  o.max_joint_acc = section.GetDouble("max_joint_acc", o.max_joint_acc, Range::Between(0.1, 1e5));
  o.com_weight = section.GetDouble("com_weight", o.com_weight, Range::Between(0, 1e6));
  o.torso_weight = section.GetDouble("torso_weight", o.torso_weight, Range::Between(0, 1e6));
  o.hand_weight = section.GetDouble("hand_weight", o.hand_weight, Range::Between(0, 1e6));
  o.hand_kp = section.GetDouble("hand_kp", o.hand_kp, gain);
  o.hand_kd = section.GetDouble("hand_kd", o.hand_kd, gain);
  o.swing_weight = section.GetDouble("swing_weight", o.swing_weight, Range::Between(0, 1e6));
  o.step_gain = section.GetDouble("step_gain", o.step_gain, Range::Between(0, 10));
  o.max_step_adjust = section.GetDouble("max_step_adjust", o.max_step_adjust, Range::Between(0, 1));
  o.swing_kp = section.GetDouble("swing_kp", o.swing_kp, gain);
  o.swing_kd = section.GetDouble("swing_kd", o.swing_kd, gain);
  o.swing_rot_kp = section.GetDouble("swing_rot_kp", o.swing_rot_kp, gain);
  o.swing_rot_kd = section.GetDouble("swing_rot_kd", o.swing_rot_kd, gain);
  o.joint_kp = section.GetDouble("joint_kp", o.joint_kp, gain);
  o.joint_kd = section.GetDouble("joint_kd", o.joint_kd, gain);
  o.kp_scale = section.GetDouble("kp_scale", o.kp_scale, Range::Between(0, 100));
  o.kd_scale = section.GetDouble("kd_scale", o.kd_scale, Range::Between(0, 1.5));
  o.tau_limit = section.GetDouble("tau_limit", o.tau_limit, Range::Between(0, 1));
  o.contact_height = section.GetDouble("contact_height", o.contact_height, Range::Between(0, 0.2));
  o.feed_forward = section.GetBool("feed_forward", o.feed_forward);

  o.anchor_to_feet = section.GetBool("anchor_to_feet", o.anchor_to_feet);
  o.contact_fallback = section.GetBool("contact_fallback", o.contact_fallback);
  o.contact.mu = section.GetDouble("mu", o.contact.mu, Range::Between(0.05, 2.0));
  o.contact.edges =
      static_cast<int>(section.GetInt("edges", o.contact.edges, Range::Between(3, 16)));
  o.contact.regularisation =
      section.GetDouble("regularisation", o.contact.regularisation, Range::Between(1e-12, 1));
  const Range w = Range::Between(0, 1e6);
  const double w_xy = section.GetDouble("weight_xy", o.contact.weights[0], w);
  const double w_z = section.GetDouble("weight_z", o.contact.weights[2], w);
  const double w_ang = section.GetDouble("weight_angular", o.contact.weights[3], w);
  o.contact.weights << w_xy, w_xy, w_z, w_ang, w_ang, w_ang;
  o.contact.dynamics_weight =
      section.GetDouble("dynamics_weight", o.contact.dynamics_weight, Range::Between(1e-3, 1e9));
  o.contact.joint_weight = section.GetDouble("weight_joint", o.contact.joint_weight, w);
  o.contact_damping =
      section.GetDouble("contact_damping", o.contact_damping, Range::Between(0, 1e3));
  o.unload_penalty = section.GetDouble("unload_penalty", o.unload_penalty, Range::Between(0, 1e3));
  o.contact.min_normal =
      section.GetDouble("min_normal", o.contact.min_normal, Range::Between(0, 200));
  section.CheckNoUnknownKeys();
  return o;
}

WholeBodyController::WholeBodyController(const mjModel* model, const robot::JointTable& joints,
                                         WbcOptions options)
    : model_(model), data_(mj_makeData(model)), options_(options) {
  if (!data_) Fail("whole-body controller: mj_makeData failed");
  const int root = RequireId(model, mjOBJ_JOINT, "floating_base_joint");
  if (model->jnt_type[root] != mjJNT_FREE) Fail("whole-body controller: the root is not free");
  root_qpos_ = model->jnt_qposadr[root];
  for (int i = 0; i < 6; ++i) dofs_[static_cast<size_t>(i)] = model->jnt_dofadr[root] + i;
  for (int j = 0; j < sim::kNumJoints; ++j) {
    const int id = RequireId(model, mjOBJ_JOINT, joints[j].name.c_str());
    dofs_[static_cast<size_t>(6 + j)] = model->jnt_dofadr[id];
    joint_qpos_[static_cast<size_t>(j)] = model->jnt_qposadr[id];
    kp_[j] = joints[j].kp * options_.kp_scale;
    kd_[j] = joints[j].kd * options_.kd_scale;
    effort_[j] = joints[j].effort;
  }
  pelvis_ = model->jnt_bodyid[root];
  torso_ = RequireId(model, mjOBJ_BODY, "torso_link");
  left_sole_geom_ = RequireId(model, mjOBJ_GEOM, "left_foot_collision");
  right_sole_geom_ = RequireId(model, mjOBJ_GEOM, "right_foot_collision");
  left_foot_ = RequireId(model, mjOBJ_BODY, "left_ankle_roll_link");
  right_foot_ = RequireId(model, mjOBJ_BODY, "right_ankle_roll_link");
  left_hand_ = RequireId(model, mjOBJ_BODY, "left_wrist_yaw_link");
  right_hand_ = RequireId(model, mjOBJ_BODY, "right_wrist_yaw_link");
  const int hand_geom = RequireId(model, mjOBJ_GEOM, "left_hand_collision");
  hand_offset_ = Eigen::Vector3d(model->geom_pos[3 * hand_geom], model->geom_pos[3 * hand_geom + 1],
                                 model->geom_pos[3 * hand_geom + 2]);
  full_m_.resize(model->nv, model->nv);
  bias_.resize(model->nv);
  jac_scratch_.resize(3, model->nv);
}

void WholeBodyController::SoleCorners(int body, std::array<Eigen::Vector3d, 4>& corners) const {
  const int geom = body == left_foot_ ? left_sole_geom_ : right_sole_geom_;
  const Eigen::Vector3d c(model_->geom_pos[3 * geom], model_->geom_pos[3 * geom + 1],
                          model_->geom_pos[3 * geom + 2]);
  const Eigen::Vector3d h(model_->geom_size[3 * geom], model_->geom_size[3 * geom + 1],
                          model_->geom_size[3 * geom + 2]);
  const Eigen::Matrix3d r = BodyRotation(data_.get(), body);
  const Eigen::Vector3d p = BodyPos(data_.get(), body);
  int i = 0;
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      corners[static_cast<size_t>(i++)] =
          p + r * (c + Eigen::Vector3d(sx * h.x(), sy * h.y(), -h.z()));
    }
  }
}

Eigen::MatrixXd WholeBodyController::PointJacobian(const Eigen::Vector3d& point, int body) const {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac(3, model_->nv);
  mj_jac(model_, data_.get(), jac.data(), nullptr, point.data(), body);
  Eigen::MatrixXd out(3, kRobotDofs);
  for (int i = 0; i < kRobotDofs; ++i) out.col(i) = jac.col(dofs_[static_cast<size_t>(i)]);
  return out;
}

Eigen::MatrixXd WholeBodyController::BodyJacobian(int body) const {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jp(3, model_->nv),
      jr(3, model_->nv);
  mj_jacBody(model_, data_.get(), jp.data(), jr.data(), body);
  Eigen::MatrixXd out(6, kRobotDofs);
  for (int i = 0; i < kRobotDofs; ++i) {
    out.block<3, 1>(0, i) = jp.col(dofs_[static_cast<size_t>(i)]);
    out.block<3, 1>(3, i) = jr.col(dofs_[static_cast<size_t>(i)]);
  }
  return out;
}

std::array<Eigen::Vector3d, 2> WholeBodyController::FootPositions() const {
  return {BodyPos(data_.get(), left_foot_), BodyPos(data_.get(), right_foot_)};
}

std::array<Eigen::Quaterniond, 2> WholeBodyController::FootOrientations() const {
  return {Eigen::Quaterniond(BodyRotation(data_.get(), left_foot_)),
          Eigen::Quaterniond(BodyRotation(data_.get(), right_foot_))};
}

std::array<Eigen::Vector3d, 2> WholeBodyController::HandPositions() const {
  const mjData* d = data_.get();
  return {BodyPos(d, left_hand_) + BodyRotation(d, left_hand_) * hand_offset_,
          BodyPos(d, right_hand_) + BodyRotation(d, right_hand_) * hand_offset_};
}

Eigen::Quaterniond WholeBodyController::TorsoOrientation() const {
  return Eigen::Quaterniond(BodyRotation(data_.get(), torso_));
}

Eigen::Vector3d WholeBodyController::Com(const Eigen::VectorXd& qpos) {
  mjData* d = data_.get();
  for (int i = 0; i < model_->nq; ++i) d->qpos[i] = qpos[i];
  mj_kinematics(model_, d);
  mj_comPos(model_, d);
  return {d->subtree_com[3 * pelvis_], d->subtree_com[3 * pelvis_ + 1],
          d->subtree_com[3 * pelvis_ + 2]};
}

WbcOutput WholeBodyController::Compute(const mjData* state, const WbcReference& ref_in) {
  WbcReference ref = ref_in;
  const mjModel* m = model_;
  mjData* d = data_.get();
  mju_copy(d->qpos, state->qpos, m->nq);
  mju_copy(d->qvel, state->qvel, m->nv);
  d->time = state->time;
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  mj_comVel(m, d);
  mj_rne(m, d, 0, bias_.data());
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> mfull(
      full_m_.data(), m->nv, m->nv);
  mj_fullM(m, full_m_.data(), d->qM);  // symmetric: row/column major alike

  RobotVector v, h;
  Eigen::Matrix<double, kRobotDofs, kRobotDofs> mr;
  for (int i = 0; i < kRobotDofs; ++i) {
    const int di = dofs_[static_cast<size_t>(i)];
    v[i] = d->qvel[di];
    h[i] = bias_[di];
    for (int j = 0; j < kRobotDofs; ++j) mr(i, j) = mfull(di, dofs_[static_cast<size_t>(j)]);
  }
  sim::JointVector q, dq;
  for (int j = 0; j < sim::kNumJoints; ++j) {
    q[j] = d->qpos[joint_qpos_[static_cast<size_t>(j)]];
    dq[j] = v[6 + j];
  }

  WbcOutput out;
  // Measured CoM and its velocity (CoM Jacobian).
  out.com = Eigen::Vector3d(d->subtree_com[3 * pelvis_], d->subtree_com[3 * pelvis_ + 1],
                            d->subtree_com[3 * pelvis_ + 2]);
  {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jc(3, m->nv);
    mj_jacSubtreeCom(m, d, jc.data(), pelvis_);
    Eigen::VectorXd qv = Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv);
    out.com_vel = jc * qv;
  }

  // 1. Contacts at the stance soles' corners (a sole counts when its lowest corner is on the
  // floor).
  std::vector<ContactPoint> points;
  std::array<Eigen::Vector3d, 4> corners;
  auto add_sole = [&](int side, double regularisation) {
    const int body = side == 0 ? left_foot_ : right_foot_;
    SoleCorners(body, corners);
    double lowest = corners[0].z();
    for (const auto& c : corners) lowest = std::min(lowest, c.z());
    if (lowest > options_.contact_height) return;
    (side == 0 ? out.left_contact : out.right_contact) = true;
    for (const auto& c : corners) {
      ContactPoint p;
      p.position = c;
      p.regularisation = regularisation;
      p.jacobian = PointJacobian(c, body);
      points.push_back(std::move(p));
    }
  };
  for (int side = 0; side < 2; ++side) {
    if (!(side == 0 ? ref.left_stance : ref.right_stance)) continue;
    const double load = std::clamp(side == 0 ? ref.left_load : ref.right_load, 0.0, 1.0);
    const double u = (1.0 - load) / std::max(load, 0.05);
    add_sole(side, options_.unload_penalty * u * u);
  }
  if (points.empty() && options_.contact_fallback) {
    for (int side = 0; side < 2; ++side) add_sole(side, 0.0);
  }
  out.contact_points = static_cast<int>(points.size());
  balance::Polygon support;
  double support_floor = 0.0;
  if (!points.empty()) {
    std::vector<balance::Point2> xy;
    for (const auto& p : points) {
      xy.push_back(p.position.head<2>());
      support_floor += p.position.z() / static_cast<double>(points.size());
    }
    support = balance::ConvexHull(xy);
  }

  if (options_.anchor_to_feet && (out.left_contact || out.right_contact)) {
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    int n = 0;
    if (out.left_contact) {
      offset += (BodyPos(d, left_foot_) - ref.left_foot).head<2>();
      ++n;
    }
    if (out.right_contact) {
      offset += (BodyPos(d, right_foot_) - ref.right_foot).head<2>();
      ++n;
    }
    out.anchor_offset = offset / n;
    ref.com.head<2>() += out.anchor_offset;
  }
  const Eigen::Vector3d ce = ref.com - out.com;
  const Eigen::Vector3d cve = ref.com_vel - out.com_vel;

  // 2. Desired accelerations.
  RobotVector a_des = RobotVector::Zero();
  Eigen::Vector3d a_lin = ref.pelvis_acc;
  Eigen::Vector3d a_com_des = ref.com_acc;
  a_com_des.z() += options_.com_kp_z * ce.z() + options_.com_kd_z * cve.z();
  if (options_.cp_kp > 0 && !points.empty()) {
    const double height = std::max(0.2, out.com.z() - support_floor);
    const double omega = std::sqrt(9.81 / height);
    const Eigen::Vector2d p_ref = ref.com.head<2>() - ref.com_acc.head<2>() / (omega * omega);
    const Eigen::Vector2d xi = out.com.head<2>() + out.com_vel.head<2>() / omega;
    const Eigen::Vector2d xi_ref = ref.com.head<2>() + ref.com_vel.head<2>() / omega;
    const Eigen::Vector2d p_want = p_ref + (1.0 + options_.cp_kp / omega) * (xi - xi_ref);
    out.zmp_desired =
        options_.clamp_zmp ? balance::Project(support, p_want, options_.support_margin) : p_want;
    if (!options_.clamp_zmp && !balance::Contains(support, p_want)) out.zmp_clamped = true;
    if (options_.clamp_zmp) out.zmp_clamped = (out.zmp_desired - p_want).norm() > 1e-9;
    const Eigen::Vector2d a_com = omega * omega * (out.com.head<2>() - out.zmp_desired);
    a_lin.head<2>() += a_com - ref.com_acc.head<2>();
    a_com_des.head<2>() = a_com;
  } else {
    a_lin.head<2>() += options_.com_kp * ce.head<2>() + options_.com_kd * cve.head<2>();
    a_com_des.head<2>() += options_.com_kp * ce.head<2>() + options_.com_kd * cve.head<2>();
  }
  a_lin.z() += options_.com_kp_z * ce.z() + options_.com_kd_z * cve.z();
  const Eigen::Matrix3d r_pelvis = BodyRotation(d, pelvis_);
  const Eigen::Quaterniond q_pelvis(r_pelvis);
  const Eigen::Vector3d w_world = r_pelvis * v.segment<3>(3);
  const Eigen::Vector3d rot_err = Log(ref.pelvis_quat * q_pelvis.conjugate());
  const Eigen::Vector3d alpha_world = ref.pelvis_angacc + options_.rot_kp * rot_err +
                                      options_.rot_kd * (ref.pelvis_angvel - w_world);
  auto clip_norm = [](const Eigen::Vector3d& x, double max) -> Eigen::Vector3d {
    const double n = x.norm();
    return n > max ? Eigen::Vector3d(x * (max / n)) : x;
  };
  a_des.head<3>() = clip_norm(a_lin, options_.max_linear_acc);
  a_des.segment<3>(3) = r_pelvis.transpose() * clip_norm(alpha_world, options_.max_angular_acc);
  a_des.tail<sim::kNumJoints>() =
      (ref.ddq + options_.joint_kp * (ref.q - q) + options_.joint_kd * (ref.dq - dq))
          .cwiseMax(-options_.max_joint_acc)
          .cwiseMin(options_.max_joint_acc);

  // Known hand loads.
  RobotVector known = RobotVector::Zero();  // J_h' f_h
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector3d& f = side == 0 ? ref.left_hand_force : ref.right_hand_force;
    if (f.squaredNorm() == 0) continue;
    const int body = side == 0 ? left_hand_ : right_hand_;
    const Eigen::Vector3d c = BodyPos(d, body) + BodyRotation(d, body) * hand_offset_;
    known += PointJacobian(c, body).transpose() * f;
  }

  // 3. The QP: accelerations consistent with the stance soles, forces in their pyramids, joint
  // torques by inverse dynamics.
  WholeBodyProblem qp;
  qp.mass = mr;
  qp.bias = h;
  qp.known = known;
  qp.desired = a_des;
  const int feet = (out.left_contact ? 1 : 0) + (out.right_contact ? 1 : 0);
  qp.constraint.resize(6 * feet, kRobotDofs);
  qp.constraint_rhs.resize(6 * feet);
  int row = 0;
  for (int side = 0; side < 2; ++side) {
    if (!(side == 0 ? out.left_contact : out.right_contact)) continue;
    const Eigen::MatrixXd j = BodyJacobian(side == 0 ? left_foot_ : right_foot_);
    qp.constraint.middleRows(row, 6) = j;
    qp.constraint_rhs.segment(row, 6) = -options_.contact_damping * (j * v);
    row += 6;
  }
  qp.points = std::move(points);
  if (options_.com_weight > 0) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jc(3, m->nv);
    mj_jacSubtreeCom(m, d, jc.data(), pelvis_);
    AccelerationTask task;
    task.jacobian.resize(3, kRobotDofs);
    for (int i = 0; i < kRobotDofs; ++i)
      task.jacobian.col(i) = jc.col(dofs_[static_cast<size_t>(i)]);
    task.target = clip_norm(a_com_des, options_.max_linear_acc);
    task.weight = options_.com_weight;
    qp.tasks.push_back(std::move(task));
  }
  if (options_.hand_weight > 0) {
    for (int side = 0; side < 2; ++side) {
      if (!(side == 0 ? ref.has_left_hand_target : ref.has_right_hand_target)) continue;
      const int body = side == 0 ? left_hand_ : right_hand_;
      const Eigen::Vector3d c = BodyPos(d, body) + BodyRotation(d, body) * hand_offset_;
      AccelerationTask task;
      task.jacobian = PointJacobian(c, body);
      const Eigen::Vector3d target = side == 0 ? ref.left_hand_target : ref.right_hand_target;
      task.target =
          clip_norm(options_.hand_kp * (target - c) - options_.hand_kd * (task.jacobian * v),
                    5 * options_.max_linear_acc);
      task.weight = options_.hand_weight;
      qp.tasks.push_back(std::move(task));
    }
  }
  if (options_.torso_weight > 0) {
    const Eigen::MatrixXd j = BodyJacobian(torso_).bottomRows(3);
    const Eigen::Matrix3d rot = BodyRotation(d, torso_);
    AccelerationTask task;
    task.jacobian = j;
    task.target =
        clip_norm(options_.rot_kp * Log(ref.torso_quat * Eigen::Quaterniond(rot).conjugate()) +
                      options_.rot_kd * (ref.torso_angvel - j * v),
                  options_.max_angular_acc);
    task.weight = options_.torso_weight;
    qp.tasks.push_back(std::move(task));
  }
  if (options_.swing_weight > 0) {
    for (int side = 0; side < 2; ++side) {
      if (side == 0 ? out.left_contact : out.right_contact) continue;
      const int body = side == 0 ? left_foot_ : right_foot_;
      const Eigen::MatrixXd j = BodyJacobian(body);
      const Eigen::Matrix<double, 6, 1> vel = j * v;
      Eigen::Vector3d target_pos = side == 0 ? ref.left_foot : ref.right_foot;
      target_pos.head<2>() += out.anchor_offset;
      if (options_.step_gain > 0) {
        const double omega = std::sqrt(9.81 / std::max(0.2, out.com.z()));
        Eigen::Vector2d adjust =
            options_.step_gain * ((out.com.head<2>() + out.com_vel.head<2>() / omega) -
                                  (ref.com.head<2>() + ref.com_vel.head<2>() / omega));
        if (adjust.norm() > options_.max_step_adjust) {
          adjust *= options_.max_step_adjust / adjust.norm();
        }
        target_pos.head<2>() += adjust;
      }
      const Eigen::Quaterniond target_q = side == 0 ? ref.left_foot_quat : ref.right_foot_quat;
      const Eigen::Vector3d ref_vel = side == 0 ? ref.left_foot_vel : ref.right_foot_vel;
      const Eigen::Vector3d ref_w = side == 0 ? ref.left_foot_angvel : ref.right_foot_angvel;
      const Eigen::Matrix3d rot = BodyRotation(d, body);
      AccelerationTask task;
      task.jacobian = j;
      task.target.resize(6);
      task.target.head<3>() = clip_norm(options_.swing_kp * (target_pos - BodyPos(d, body)) +
                                            options_.swing_kd * (ref_vel - vel.head<3>()),
                                        5 * options_.max_linear_acc);
      task.target.tail<3>() =
          clip_norm(options_.swing_rot_kp * Log(target_q * Eigen::Quaterniond(rot).conjugate()) +
                        options_.swing_rot_kd * (ref_w - vel.tail<3>()),
                    5 * options_.max_angular_acc);
      task.weight = options_.swing_weight;
      qp.tasks.push_back(std::move(task));
    }
  }
  out.contacts = SolveWholeBody(qp, options_.contact);
  const Eigen::VectorXd& tau_joints = out.contacts.torque;

  sim::PdCommand& cmd = out.command;
  cmd.q = ref.q;
  cmd.dq = ref.dq;
  cmd.kp = kp_;
  cmd.kd = kd_;
  if (options_.feed_forward) {
    for (int j = 0; j < sim::kNumJoints; ++j) {
      const double lim = options_.tau_limit * effort_[j];
      const double sat = std::abs(tau_joints[j]) / effort_[j];
      if (sat > out.ff_saturation) {
        out.ff_saturation = sat;
        out.ff_saturation_joint = j;
      }
      cmd.tau[j] = std::clamp(tau_joints[j], -lim, lim);
    }
  }
  return out;
}

}  // namespace dart::control
