// Whole-body controller of the G1 (one control step at a time, on MuJoCo's rigid-body dynamics):
//
//  1. Desired accelerations. Joints: the reference acceleration plus optional joint PD at the
//     acceleration level. Base: the reference pelvis acceleration plus balance feedback, a PD on
//     the centre of mass (linear rows) and on the pelvis orientation (angular rows).
//  2. Contacts: the stance soles' corner points (4 per foot, only feet the reference puts in
//     stance that are also within `contact_height` of the floor), each with a friction pyramid.
//     Known external loads (a held box's weight and the grip on the hands) enter as forces.
//  3. The whole-body QP (contact_solver.h): accelerations closest to the desired ones that keep
//     the stance soles still, with the base moved by contact forces only (friction cones, centre
//     of pressure on the soles); joint torques by inverse dynamics,
//     tau = (M a + h - J_c' f - J_h' f_h)_joints, sent as the feed-forward of the unitree PD
//     command around the reference joints (kp, kd from the joint table, scaled), clamped to the
//     effort limits by the PD.
//
// Only actuators and contacts move the robot: the controller never applies a force to the base.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "dart/control/contact_solver.h"
#include "dart/core/config.h"
#include "dart/robot/joint_table.h"
#include "dart/robot/robot_model.h"
#include "dart/sim/pd_control.h"

namespace dart::control {

inline constexpr int kRobotDofs = 6 + robot::kNumJoints;  // free joint + 29 joints
using RobotVector = Eigen::Matrix<double, kRobotDofs, 1>;

// The QP options of the controller: the solver's, with the base's angular acceleration weighted
// 20x its linear one (the pelvis orientation gives way last when the contacts cannot supply
// everything; chosen by the sweep in docs/control.md).
inline ContactSolverOptions WbcContactDefaults() {
  ContactSolverOptions c;
  c.weights << 1, 1, 1, 20, 20, 20;
  return c;
}

struct WbcOptions {
  ContactSolverOptions contact = WbcContactDefaults();
  // Balance feedback (1/s^2, 1/s): CoM PD into the base's linear acceleration, pelvis
  // orientation PD into its angular acceleration.
  double com_kp = 100.0, com_kd = 20.0;
  double com_kp_z = 100.0, com_kd_z = 20.0;
  double rot_kp = 200.0, rot_kd = 28.0;
  // Capture-point balance (horizontal): the desired ZMP is the reference's cart-table ZMP plus
  // (1 + cp_kp / omega) times the capture-point error (with clamp_zmp, clamped into the support
  // polygon of the contact points shrunk by support_margin); the CoM acceleration follows from
  // the linear inverted pendulum. cp_kp <= 0 selects the plain CoM PD (com_kp, com_kd) instead.
  // The default was chosen by a sweep over 13 LAFAN1 windows and the demo (docs/control.md).
  double cp_kp = 12.0;           // 1/s
  double support_margin = 0.01;  // m
  // false: the capture-point law's ZMP is not clamped (the QP's contact limits decide what is
  // feasible, angular momentum included); the LIP ZMP of a whole-body reference can lie outside
  // the soles where the multibody ZMP does not.
  bool clamp_zmp = false;
  // The desired base accelerations (reference + feedback) are clipped to these norms: spikes of a
  // reference (stance switches, IK jumps) must not turn into torques far beyond the limits.
  double max_linear_acc = 10.0;   // m/s^2
  double max_angular_acc = 50.0;  // rad/s^2
  double max_joint_acc = 200.0;   // rad/s^2, per joint
  // Task-space terms of the QP (weight 0: off). CoM: its acceleration follows the balance law
  // (capture point in x-y, com_kp_z / com_kd_z in z). Swing soles: their pose follows the
  // reference's (shifted with the stance soles like the CoM) by a PD at the acceleration level.
  double com_weight = 10.0;
  double torso_weight = 10.0;
  // Hands with a target (WbcReference::*_hand_target, e.g. on the box while holding it): PD on
  // the hand collision-geom centre at the acceleration level.
  double hand_weight = 1.0;
  double hand_kp = 400.0, hand_kd = 40.0;  // the torso's orientation (PD with rot_kp, rot_kd)
  double swing_weight = 10.0;
  double swing_kp = 400.0, swing_kd = 40.0;          // position, 1/s^2 and 1/s
  double swing_rot_kp = 400.0, swing_rot_kd = 40.0;  // orientation
  // Stepping strategy: a swing sole's target moves by step_gain times the capture-point error
  // (x-y, clipped to max_step_adjust), so a robot that lags or leads its reference steps to
  // where it can stop (capture point stepping).
  double step_gain = 1.0;
  double max_step_adjust = 0.15;  // m
  // Joint PD at the acceleration level (1/s^2, 1/s); 0 leaves joint feedback to the motor PD.
  double joint_kp = 0.0, joint_kd = 0.0;
  // Motor PD around the reference (scales of the joint table's kp and kd).
  double kp_scale = 1.0, kd_scale = 1.0;
  // Feed-forward torque limit as a fraction of each joint's effort limit.
  double tau_limit = 1.0;
  // A stance foot counts only when its lowest sole corner is below this height (m).
  double contact_height = 0.02;
  // Stance soles: desired sole acceleration = -contact_damping x sole velocity (1/s).
  double contact_damping = 20.0;
  // Force regulariser of a sole at load l: unload_penalty ((1 - l) / max(l, 0.05))^2 per N^2.
  double unload_penalty = 1e-4;
  bool feed_forward = true;  // false: PD only (for comparison)

  // The reference CoM is taken relative to the stance soles: shifted (x, y) by how far the
  // actual soles in contact are from the reference's, so drift in foot placement does not turn
  // into a CoM target beyond the actual support.
  bool anchor_to_feet = true;
  // When no stance sole of the reference is on the floor (the next stance foot has not touched
  // down yet, the last one is lifting), the soles that are on the floor in physics are the
  // contacts, fully loaded: without any contact the QP can only reach the base's targets by
  // swinging the arms, and does.
  bool contact_fallback = true;

  // Reads the keys above (contact: mu, edges, regularisation, angular_weight, min_normal) from
  // a section; unknown keys are reported.
  static WbcOptions FromConfig(const Config& section);
};

// The reference at one control step.
struct WbcReference {
  Eigen::Vector3d pelvis_pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond pelvis_quat = Eigen::Quaterniond::Identity();
  Eigen::Vector3d pelvis_acc = Eigen::Vector3d::Zero();     // world (m/s^2)
  Eigen::Vector3d pelvis_angvel = Eigen::Vector3d::Zero();  // world (rad/s)
  Eigen::Vector3d pelvis_angacc = Eigen::Vector3d::Zero();  // world (rad/s^2)
  sim::JointVector q = sim::JointVector::Zero();
  sim::JointVector dq = sim::JointVector::Zero();
  sim::JointVector ddq = sim::JointVector::Zero();
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_acc = Eigen::Vector3d::Zero();
  bool left_stance = true, right_stance = true;
  // How much of its share a stance sole may carry, 0..1 (1: fully; lower near lift-off and
  // touch-down, so the load moves over smoothly instead of switching).
  double left_load = 1.0, right_load = 1.0;
  // The reference's sole bodies (ankle roll links): world positions, orientations, velocities.
  Eigen::Vector3d left_foot = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_foot = Eigen::Vector3d::Zero();
  Eigen::Quaterniond left_foot_quat = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond right_foot_quat = Eigen::Quaterniond::Identity();
  Eigen::Vector3d left_foot_vel = Eigen::Vector3d::Zero(), right_foot_vel = Eigen::Vector3d::Zero();
  Eigen::Quaterniond torso_quat = Eigen::Quaterniond::Identity();  // torso_link
  Eigen::Vector3d torso_angvel = Eigen::Vector3d::Zero();
  Eigen::Vector3d left_foot_angvel = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_foot_angvel = Eigen::Vector3d::Zero();
  // Hand targets (world, hand collision-geom centres); used when has_*_hand_target.
  bool has_left_hand_target = false, has_right_hand_target = false;
  Eigen::Vector3d left_hand_target = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_hand_target = Eigen::Vector3d::Zero();
  // Known forces on the hands (world, N, at the hand geoms' centres): e.g. a held box's load.
  Eigen::Vector3d left_hand_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_hand_force = Eigen::Vector3d::Zero();
};

struct WbcOutput {
  sim::PdCommand command;
  ContactSolution contacts;
  int contact_points = 0;
  bool left_contact = false, right_contact = false;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // measured
  Eigen::Vector3d com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector2d anchor_offset = Eigen::Vector2d::Zero();  // applied to the reference CoM
  double ff_saturation = 0.0;    // largest |tau_ff| / effort before the limit
  int ff_saturation_joint = -1;  // its joint (canonical index)
  bool zmp_clamped = false;      // the capture-point law wanted a ZMP outside the support
  Eigen::Vector2d zmp_desired = Eigen::Vector2d::Zero();
};

class WholeBodyController {
 public:
  // `model` is the scene model (the robot, maybe a box): the controller keeps a pointer and its
  // own scratch mjData. Throws dart::Error when the model has no G1 (pelvis free joint, joints).
  WholeBodyController(const mjModel* model, const robot::JointTable& joints, WbcOptions options);

  // One control step from the state in `state` (same model).
  WbcOutput Compute(const mjData* state, const WbcReference& ref);

  // Robot CoM of a qpos (nq of the model), for building references; FootPositions of the same
  // call's qpos (left, right ankle roll link origins).
  Eigen::Vector3d Com(const Eigen::VectorXd& qpos);
  std::array<Eigen::Vector3d, 2> FootPositions() const;
  std::array<Eigen::Quaterniond, 2> FootOrientations() const;
  Eigen::Quaterniond TorsoOrientation() const;
  std::array<Eigen::Vector3d, 2> HandPositions() const;  // hand collision-geom centres
  const WbcOptions& options() const { return options_; }

 private:
  void SoleCorners(int body, std::array<Eigen::Vector3d, 4>& corners) const;
  Eigen::MatrixXd PointJacobian(const Eigen::Vector3d& point, int body) const;
  Eigen::MatrixXd BodyJacobian(int body) const;  // 6 x kRobotDofs: linear; angular (world)

  const mjModel* model_;
  robot::DataPtr data_;
  WbcOptions options_;
  std::array<int, kRobotDofs> dofs_{};  // model dof index of robot dof i
  sim::JointVector kp_, kd_, effort_;
  int torso_ = -1;
  int left_sole_geom_ = -1, right_sole_geom_ = -1;
  int pelvis_ = -1, left_foot_ = -1, right_foot_ = -1, left_hand_ = -1, right_hand_ = -1;
  int root_qpos_ = -1;
  std::array<int, sim::kNumJoints> joint_qpos_{};
  Eigen::Vector3d hand_offset_{0.095, 0.0, 0.002};  // hand geom centre in the wrist yaw frame
  Eigen::MatrixXd full_m_;                          // nv x nv scratch
  Eigen::VectorXd bias_;                            // nv
  Eigen::MatrixXd jac_scratch_;                     // 3 x nv
};

}  // namespace dart::control
