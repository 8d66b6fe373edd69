#include "dart/feasibility/clip_feasibility.h"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dart/core/error.h"
#include "dart/feasibility/nnls.h"
#include "dart/motion/finite_difference.h"
#include "dart/motion/object_metadata.h"
#include "dart/tasks/contact_pairs.h"

namespace dart::feasibility {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kCorners = 4;
constexpr std::array<const char*, 2> kFootGeoms = {"left_foot_collision", "right_foot_collision"};
constexpr std::array<const char*, 2> kHands = {"left_hand", "right_hand"};

// The bottom-face corners of a box geom in world coordinates (mj_kinematics done).
std::array<Vec3, kCorners> SoleCorners(const mjModel* m, const mjData* d, int geom) {
  const Eigen::Map<const Vec3> centre(d->geom_xpos + 3 * geom);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->geom_xmat + 9 * geom);
  const double* s = m->geom_size + 3 * geom;
  std::array<Vec3, kCorners> out;
  for (int c = 0; c < kCorners; ++c) {
    const Vec3 local((c & 1) ? s[0] : -s[0], (c & 2) ? s[1] : -s[1], -s[2]);
    out[static_cast<size_t>(c)] = centre + rot * local;
  }
  return out;
}

// Per-frame kinematics from the first pass.
struct FrameKinematics {
  std::array<std::array<Vec3, kCorners>, 2> corners;  // per foot
  std::array<Vec3, 2> sole;                           // foot sites
  std::array<Vec3, 2> hand;                           // hand probe points
};

}  // namespace

FeasibilityReport ScoreClip(const motion::Clip& clip, const robot::RobotModel& robot,
                            const FeasibilityOptions& options, const std::string& source) {
  const int frames = clip.frames();
  if (frames < 2) Fail("{}: {} frame(s); the feasibility score needs at least 2", source, frames);
  if (!(clip.fps > 0)) Fail("{}: fps {} is not positive", source, clip.fps);
  if (clip.root_pos.rows() != frames || clip.root_quat.rows() != frames ||
      clip.joint_pos.cols() != robot::kNumJoints) {
    Fail("{}: root or joint arrays do not match {} frames x {} joints", source, frames,
         robot::kNumJoints);
  }
  FeasibilityReport report;
  report.source = source;
  report.options = options;
  FeasibilityOptions& opt = report.options;
  const motion::ObjectProperties object = motion::ReadObjectProperties(clip, source);
  if (object.size) opt.box_size = *object.size;
  if (object.mass) opt.box_mass = *object.mass;
  if (opt.pyramid.edges < 3) Fail("{}: a friction pyramid needs at least 3 edges", source);

  // A copy of the model without contacts or other constraints: what remains of qfrc_inverse
  // is what the environment and the motors must supply.
  robot::ModelPtr model(mj_copyModel(nullptr, robot.model()));
  mjModel* m = model.get();
  m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_CONSTRAINT;
  robot::DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int nv = m->nv;
  const robot::JointTable& joints = robot.joints();
  const int base = robot.BaseQposAdr();
  const int base_dof = m->jnt_dofadr[robot.BaseJoint()];
  const int pelvis = m->jnt_bodyid[robot.BaseJoint()];
  const double dt = 1.0 / clip.fps;
  const Vec3 gravity(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);

  // qpos, then qvel and qacc by finite differences in the tangent space (mj_differentiatePos:
  // free-joint linear velocity in world, angular velocity in the body frame).
  std::vector<Eigen::VectorXd> qpos(static_cast<size_t>(frames));
  for (int t = 0; t < frames; ++t) {
    Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m->qpos0, m->nq);
    q.segment<3>(base) = clip.RootPos(t);
    Eigen::Vector4d quat = clip.root_quat.row(t).transpose();
    q.segment<4>(base + 3) = quat.normalized();
    for (const robot::JointInfo& j : joints) q(j.qpos_adr) = clip.joint_pos(t, j.index);
    qpos[static_cast<size_t>(t)] = q;
  }
  std::vector<Eigen::VectorXd> vfwd(static_cast<size_t>(frames - 1), Eigen::VectorXd(nv));
  for (int t = 0; t + 1 < frames; ++t) {
    mj_differentiatePos(m, vfwd[static_cast<size_t>(t)].data(), dt,
                        qpos[static_cast<size_t>(t)].data(),
                        qpos[static_cast<size_t>(t + 1)].data());
  }
  auto qvel = [&](int t) -> Eigen::VectorXd {
    if (t == 0) return vfwd.front();
    if (t == frames - 1) return vfwd.back();
    return 0.5 * (vfwd[static_cast<size_t>(t - 1)] + vfwd[static_cast<size_t>(t)]);
  };
  // Second differences amplify the references' jitter by fps^2 (frame-to-frame swings of
  // 100 N in the demo's vertical force): qacc is averaged over a centred window.
  std::vector<Eigen::VectorXd> raw_acc(static_cast<size_t>(frames), Eigen::VectorXd::Zero(nv));
  for (int t = 0; t < frames && frames >= 3; ++t) {
    const int c = std::clamp(t, 1, frames - 2);
    raw_acc[static_cast<size_t>(t)] =
        (vfwd[static_cast<size_t>(c)] - vfwd[static_cast<size_t>(c - 1)]) / dt;
  }
  const int half_window =
      std::max(0, static_cast<int>(std::lround(0.5 * opt.acceleration_window * clip.fps)));
  auto qacc = [&](int t) -> Eigen::VectorXd {
    const int lo = std::max(0, t - half_window), hi = std::min(frames - 1, t + half_window);
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(nv);
    for (int i = lo; i <= hi; ++i) sum += raw_acc[static_cast<size_t>(i)];
    return sum / (hi - lo + 1);
  };

  // Pass 1: kinematics for the contact schedule.
  std::array<int, 2> foot_geom{}, foot_site{}, foot_body{}, hand_body{};
  std::array<Vec3, 2> hand_probe;
  for (int f = 0; f < 2; ++f) {
    foot_geom[static_cast<size_t>(f)] = robot.GeomId(kFootGeoms[static_cast<size_t>(f)]);
    foot_body[static_cast<size_t>(f)] = m->geom_bodyid[foot_geom[static_cast<size_t>(f)]];
    if (m->geom_type[foot_geom[static_cast<size_t>(f)]] != mjGEOM_BOX) {
      Fail("{}: geom {} is not a box", robot.path(), kFootGeoms[static_cast<size_t>(f)]);
    }
    const tasks::ContactBody& h = tasks::FindContactBody(kHands[static_cast<size_t>(f)]);
    hand_body[static_cast<size_t>(f)] = robot.BodyId(h.body);
    hand_probe[static_cast<size_t>(f)] = Vec3(h.probe[0], h.probe[1], h.probe[2]);
  }
  foot_site = {robot.sites().left_foot, robot.sites().right_foot};

  std::vector<FrameKinematics> kin(static_cast<size_t>(frames));
  motion::RowMatrix corner_track(frames, 2 * kCorners * 3);
  for (int t = 0; t < frames; ++t) {
    mju_copy(d->qpos, qpos[static_cast<size_t>(t)].data(), m->nq);
    mj_kinematics(m, d);
    FrameKinematics& k = kin[static_cast<size_t>(t)];
    for (size_t f = 0; f < 2; ++f) {
      k.corners[f] = SoleCorners(m, d, foot_geom[f]);
      for (int c = 0; c < kCorners; ++c) {
        corner_track.block<1, 3>(t, 3 * (kCorners * static_cast<int>(f) + c)) =
            k.corners[f][static_cast<size_t>(c)].transpose();
      }
      k.sole[f] = Eigen::Map<const Vec3>(d->site_xpos + 3 * foot_site[f]);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->xmat +
                                                                               9 * hand_body[f]);
      k.hand[f] = Eigen::Map<const Vec3>(d->xpos + 3 * hand_body[f]) + rot * hand_probe[f];
    }
  }
  const motion::RowMatrix corner_vel = motion::Differentiate(corner_track, clip.fps);
  const bool has_object = clip.has_object();
  motion::RowMatrix box_acc;
  if (has_object) {
    const motion::RowMatrix raw =
        motion::Differentiate(motion::Differentiate(clip.object_pos, clip.fps), clip.fps);
    box_acc = raw;
    for (int t = 0; t < frames; ++t) {
      const int lo = std::max(0, t - half_window), hi = std::min(frames - 1, t + half_window);
      box_acc.row(t) = raw.middleRows(lo, hi - lo + 1).colwise().mean();
    }
  }

  report.frames.resize(static_cast<size_t>(frames));
  for (int t = 0; t < frames; ++t) {
    FrameFeasibility& fr = report.frames[static_cast<size_t>(t)];
    const FrameKinematics& k = kin[static_cast<size_t>(t)];
    fr.time = t * dt;
    double lowest_all = kInf;
    for (size_t f = 0; f < 2; ++f) {
      int low = 0;
      for (int c = 1; c < kCorners; ++c) {
        if (k.corners[f][static_cast<size_t>(c)].z() < k.corners[f][static_cast<size_t>(low)].z())
          low = c;
      }
      const double z = k.corners[f][static_cast<size_t>(low)].z();
      lowest_all = std::min(lowest_all, z);
      const int col = 3 * (kCorners * static_cast<int>(f) + low);
      const double speed = std::hypot(corner_vel(t, col), corner_vel(t, col + 1));
      const bool stance = z < opt.stance_height && speed < opt.stance_speed;
      (f == 0 ? fr.left_stance : fr.right_stance) = stance;
      // Sliding: how far the contact (lowest) corner moved since the previous stance frame.
      if (stance && t > 0) {
        const FrameFeasibility& prev = report.frames[static_cast<size_t>(t - 1)];
        if (f == 0 ? prev.left_stance : prev.right_stance) {
          const Vec3 step = k.corners[f][static_cast<size_t>(low)] -
                            kin[static_cast<size_t>(t - 1)].corners[f][static_cast<size_t>(low)];
          fr.sliding = std::max(fr.sliding, std::hypot(step.x(), step.y()));
        }
      }
    }
    fr.penetration = std::max(0.0, -lowest_all);
    if (has_object) {
      for (size_t h = 0; h < 2; ++h) {
        const double dist =
            tasks::PointBoxDistance(k.hand[h], clip.ObjectPos(t), clip.ObjectQuat(t), opt.box_size);
        (h == 0 ? fr.left_hand : fr.right_hand) = dist <= opt.hand_distance;
      }
      fr.box_held = (fr.left_hand || fr.right_hand) &&
                    clip.object_pos(t, 2) > clip.object_pos(0, 2) + opt.airborne_margin;
    }
  }

  // Pass 2: inverse dynamics and the contact split.
  const Vec3 up = Vec3::UnitZ();
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, nv);  // MuJoCo's layout
  for (int t = 0; t < frames; ++t) {
    FrameFeasibility& fr = report.frames[static_cast<size_t>(t)];
    const FrameKinematics& k = kin[static_cast<size_t>(t)];
    const Eigen::VectorXd v = qvel(t), a = qacc(t);
    mju_copy(d->qpos, qpos[static_cast<size_t>(t)].data(), m->nq);
    mju_copy(d->qvel, v.data(), nv);
    mju_copy(d->qacc, a.data(), nv);
    mj_inverse(m, d);
    const Eigen::Map<const Eigen::VectorXd> qfrc(d->qfrc_inverse, nv);
    const Vec3 com(d->subtree_com[0], d->subtree_com[1], d->subtree_com[2]);
    // Root generalised force: world force, and the moment about the pelvis origin in the pelvis
    // frame; moved to the CoM.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->xmat + 9 * pelvis);
    const Vec3 pelvis_pos(d->xpos + 3 * pelvis);
    Vec3 force = qfrc.segment<3>(base_dof);
    fr.pelvis_moment = qfrc.segment<3>(base_dof + 3).norm();
    Vec3 moment = rot * qfrc.segment<3>(base_dof + 3) + (pelvis_pos - com).cross(force);
    // A held box is part of the supported system: its m (a - g) enters at its centre; the hands
    // pass it on (the joints feel it, split equally over the touching hands).
    Vec3 box_force = Vec3::Zero();
    if (fr.box_held) {
      box_force = opt.box_mass * (box_acc.row(t).transpose() - gravity);
      force += box_force;
      moment += (clip.ObjectPos(t) - com).cross(box_force);
    }
    fr.required_force = force;
    fr.required_moment = moment;

    std::vector<Vec3> points;
    std::vector<int> point_body;
    std::vector<Eigen::Vector2d> planar;
    for (size_t f = 0; f < 2; ++f) {
      if (!(f == 0 ? fr.left_stance : fr.right_stance)) continue;
      int low = 0;
      for (int c = 0; c < kCorners; ++c) {
        if (k.corners[f][static_cast<size_t>(c)].z() < k.corners[f][static_cast<size_t>(low)].z())
          low = c;
      }
      for (int c = 0; c < kCorners; ++c) {
        const Vec3& p = k.corners[f][static_cast<size_t>(c)];
        if (c != low && p.z() >= opt.stance_height) continue;
        points.emplace_back(p.x(), p.y(), 0.0);  // the contact is on the floor
        point_body.push_back(foot_body[f]);
        planar.emplace_back(p.x(), p.y());
      }
    }
    fr.contact_points = static_cast<int>(points.size());
    Eigen::VectorXd wrench(6);
    wrench << force, moment;
    const Eigen::MatrixXd basis = PyramidWrenchBasis(points, up, com, opt.pyramid);
    const NnlsResult sol = SolveNnls(basis, wrench, opt.regularisation);
    fr.solver_converged = sol.converged;
    fr.residual_force = -sol.residual.head<3>();
    fr.residual_moment = -sol.residual.tail<3>();

    if (auto zmp = ZeroMomentPoint(force, moment, com)) {
      fr.has_zmp = true;
      fr.zmp = *zmp;
      fr.zmp_outside = SignedDistanceToPolygon(*zmp, ConvexHull(planar));
    } else {
      fr.zmp_outside = kInf;
    }

    // Joint torques once the feet supply their forces and the hands carry the box.
    Eigen::VectorXd tau = qfrc;
    const std::vector<Vec3> forces =
        PyramidPointForces(static_cast<int>(points.size()), up, opt.pyramid, sol.x);
    for (size_t i = 0; i < points.size(); ++i) {
      mj_jac(m, d, jacp.data(), nullptr, points[i].data(), point_body[i]);
      tau -= jacp.transpose() * forces[i];
    }
    const int holding = static_cast<int>(fr.left_hand) + static_cast<int>(fr.right_hand);
    if (fr.box_held && holding > 0) {
      for (size_t h = 0; h < 2; ++h) {
        if (!(h == 0 ? fr.left_hand : fr.right_hand)) continue;
        mj_jac(m, d, jacp.data(), nullptr, k.hand[h].data(), hand_body[h]);
        tau += jacp.transpose() * (box_force / holding);
      }
    }
    for (const robot::JointInfo& j : joints) {
      const double excess = std::abs(tau(j.dof_adr)) - j.effort;
      if (excess > fr.torque_excess) {
        fr.torque_excess = excess;
        fr.torque_excess_joint = j.index;
      }
    }
    fr.infeasible = fr.residual_force.norm() > opt.max_residual_force ||
                    fr.residual_moment.norm() > opt.max_residual_moment ||
                    fr.zmp_outside > opt.max_zmp_outside;
  }

  // Summary.
  FeasibilitySummary& s = report.summary;
  s.frames = frames;
  s.fps = clip.fps;
  s.robot_weight = robot.TotalMass() * gravity.norm();
  int outside_finite = 0;
  for (const FrameFeasibility& fr : report.frames) {
    const int feet = static_cast<int>(fr.left_stance) + static_cast<int>(fr.right_stance);
    s.flight_frames += feet == 0;
    s.single_support_frames += feet == 1;
    s.double_support_frames += feet == 2;
    s.box_held_frames += fr.box_held;
    s.infeasible_frames += fr.infeasible;
    const double rf = fr.residual_force.norm(), rm = fr.residual_moment.norm();
    s.mean_residual_force += rf;
    s.mean_residual_moment += rm;
    s.max_residual_force = std::max(s.max_residual_force, rf);
    s.max_residual_moment = std::max(s.max_residual_moment, rm);
    const double qf = fr.required_force.norm(), qm = fr.required_moment.norm();
    s.mean_required_force += qf;
    s.mean_required_moment += qm;
    s.mean_pelvis_moment += fr.pelvis_moment;
    s.max_pelvis_moment = std::max(s.max_pelvis_moment, fr.pelvis_moment);
    s.max_required_force = std::max(s.max_required_force, qf);
    s.max_required_moment = std::max(s.max_required_moment, qm);
    s.zmp_outside_margin_frames += fr.zmp_outside > opt.max_zmp_outside;
    if (fr.zmp_outside > 0) {
      ++s.zmp_outside_frames;
      s.zmp_outside_single_support_frames += feet == 1;
      if (std::isfinite(fr.zmp_outside)) {
        ++outside_finite;
        s.mean_zmp_outside += fr.zmp_outside;
        s.max_zmp_outside = std::max(s.max_zmp_outside, fr.zmp_outside);
      }
    }
    if (fr.torque_excess > s.max_torque_excess) {
      s.max_torque_excess = fr.torque_excess;
      s.max_torque_excess_joint = joints[fr.torque_excess_joint].name;
    }
    s.max_sliding = std::max(s.max_sliding, fr.sliding);
    s.total_sliding += fr.sliding;
    s.max_penetration = std::max(s.max_penetration, fr.penetration);
    s.unconverged_frames += !fr.solver_converged;
  }
  s.mean_residual_force /= frames;
  s.mean_residual_moment /= frames;
  s.mean_required_force /= frames;
  s.mean_required_moment /= frames;
  s.mean_pelvis_moment /= frames;
  if (outside_finite > 0) s.mean_zmp_outside /= outside_finite;
  return report;
}

}  // namespace dart::feasibility
