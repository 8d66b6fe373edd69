#include "dart/filter/dynamics_filter.h"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "dart/balance/preview_controller.h"
#include "dart/balance/support_polygon.h"
#include "dart/core/error.h"
#include "dart/filter/contact_schedule.h"
#include "dart/kinematics/clip_ik.h"
#include "dart/kinematics/whole_body_ik.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/object_metadata.h"
#include "dart/tasks/contact_pairs.h"

namespace dart::filter {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
constexpr int kCorners = 4;
constexpr std::array<const char*, 2> kFootSites = {"left_foot", "right_foot"};
constexpr std::array<const char*, 2> kFootGeoms = {"left_foot_collision", "right_foot_collision"};
constexpr std::array<const char*, 2> kHands = {"left_hand", "right_hand"};
constexpr const char* kPelvis = "pelvis";
constexpr const char* kTorso = "torso_link";
// Every IK target is solved to this (m, rad), far below the option tolerances: a solve that
// stopped as soon as its targets were within their tolerances would land at a slightly different
// point in each frame, and that jitter, twice differentiated at 50 fps, swamps the dynamics
// (1 mm of noise is 5 m/s^2; 1e-5 m is 0.05 m/s^2). The option tolerances decide which frames
// count as failed.
constexpr double kSolveTolerance = 1e-5;

size_t U(int i) { return static_cast<size_t>(i); }

// The sole geometry of one foot: the bottom-face corners relative to the sole site, in the
// foot's body frame (the site frame has the body's orientation).
struct FootGeometry {
  int site = -1;
  std::array<Vec3, kCorners> corners;
};

FootGeometry LoadFoot(const robot::RobotModel& robot, int f) {
  const mjModel* m = robot.model();
  FootGeometry g;
  g.site = robot.SiteId(kFootSites[U(f)]);
  const int geom = robot.GeomId(kFootGeoms[U(f)]);
  if (m->geom_type[geom] != mjGEOM_BOX) {
    Fail("{}: geom {} is not a box", robot.path(), kFootGeoms[U(f)]);
  }
  if (m->geom_bodyid[geom] != m->site_bodyid[g.site]) {
    Fail("{}: site {} and geom {} are on different bodies", robot.path(), kFootSites[U(f)],
         kFootGeoms[U(f)]);
  }
  const Vec3 centre(m->geom_pos + 3 * geom), site(m->site_pos + 3 * g.site);
  const Quat gq(m->geom_quat[4 * geom], m->geom_quat[4 * geom + 1], m->geom_quat[4 * geom + 2],
                m->geom_quat[4 * geom + 3]);
  const double* s = m->geom_size + 3 * geom;
  for (int c = 0; c < kCorners; ++c) {
    const Vec3 local((c & 1) ? s[0] : -s[0], (c & 2) ? s[1] : -s[1], -s[2]);
    g.corners[U(c)] = centre + gq * local - site;
  }
  return g;
}

// What the filter needs from a frame's kinematics.
struct FrameKin {
  std::array<Vec3, 2> sole;
  std::array<Mat3, 2> sole_rot;
  std::array<Vec3, 2> hand_origin;  // wrist yaw link origins
  std::array<Mat3, 2> hand_rot;
  Vec3 com = Vec3::Zero();
  Quat pelvis = Quat::Identity();
  Quat torso = Quat::Identity();
};

class Kinematics {
 public:
  explicit Kinematics(const robot::RobotModel& robot)
      : robot_(robot), data_(mj_makeData(robot.model())) {
    for (int f = 0; f < 2; ++f) {
      feet_[U(f)] = LoadFoot(robot, f);
      const tasks::ContactBody& h = tasks::FindContactBody(kHands[U(f)]);
      hand_body_[U(f)] = robot.BodyId(h.body);
      hand_probe_[U(f)] = Vec3(h.probe[0], h.probe[1], h.probe[2]);
      hand_name_[U(f)] = h.body;
      hand_geom_[U(f)] = robot.GeomId(h.geom);
    }
    pelvis_ = robot.BodyId(kPelvis);
    torso_ = robot.BodyId(kTorso);
  }

  FrameKin At(const Eigen::VectorXd& qpos) const {
    const mjModel* m = robot_.model();
    mjData* d = data_.get();
    mju_copy(d->qpos, qpos.data(), m->nq);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    FrameKin k;
    for (size_t f = 0; f < 2; ++f) {
      const int s = feet_[f].site;
      k.sole[f] = Vec3(d->site_xpos + 3 * s);
      k.sole_rot[f] = Eigen::Map<const RowMat3>(d->site_xmat + 9 * s);
      const int b = hand_body_[f];
      k.hand_origin[f] = Vec3(d->xpos + 3 * b);
      k.hand_rot[f] = Eigen::Map<const RowMat3>(d->xmat + 9 * b);
    }
    const int root = m->body_rootid[pelvis_];
    k.com = Vec3(d->subtree_com + 3 * root);
    k.pelvis = Quat(d->xquat[4 * pelvis_], d->xquat[4 * pelvis_ + 1], d->xquat[4 * pelvis_ + 2],
                    d->xquat[4 * pelvis_ + 3]);
    k.torso = Quat(d->xquat[4 * torso_], d->xquat[4 * torso_ + 1], d->xquat[4 * torso_ + 2],
                   d->xquat[4 * torso_ + 3]);
    return k;
  }

  const FootGeometry& foot(size_t f) const { return feet_[f]; }
  const Vec3& hand_probe(size_t h) const { return hand_probe_[h]; }
  const std::string& hand_body(size_t h) const { return hand_name_[h]; }
  // Half sizes of the hand's collision box (in the hand body frame; the geom is axis aligned).
  Vec3 HandHalfSize(size_t h) const {
    const double* s = robot_.model()->geom_size + 3 * hand_geom_[h];
    return Vec3(s[0], s[1], s[2]);
  }

 private:
  const robot::RobotModel& robot_;
  robot::DataPtr data_;
  std::array<FootGeometry, 2> feet_;
  std::array<int, 2> hand_body_{};
  std::array<int, 2> hand_geom_{};
  std::array<Vec3, 2> hand_probe_;
  std::array<std::string, 2> hand_name_;
  int pelvis_ = -1;
  int torso_ = -1;
};

double Yaw(const Mat3& r) { return std::atan2(r(1, 0), r(0, 0)); }

Vec3 RotationVector(const Mat3& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Mat3 FromRotationVector(const Vec3& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

// The lowest z of a foot's sole corners at a sole pose.
double LowestCorner(const FootGeometry& foot, const Vec3& sole, const Mat3& rot) {
  double low = std::numeric_limits<double>::infinity();
  for (const Vec3& c : foot.corners) low = std::min(low, (sole + rot * c).z());
  return low;
}

// The cleaned feet: per frame, the sole target pose and the stance flags.
struct FeetPlan {
  std::array<std::vector<bool>, 2> stance;
  std::array<std::vector<Vec3>, 2> pos;
  std::array<std::vector<Mat3>, 2> rot;
  std::array<int, 2> segments{};
  double max_correction = 0.0, max_rotation = 0.0;
};

// The qpos addresses and limits of a foot's ankle pitch and roll joints.
struct AnkleJoints {
  int pitch = -1, roll = -1;
  double pitch_lower = 0, pitch_upper = 0, roll_lower = 0, roll_upper = 0;
};

AnkleJoints FindAnkle(const robot::RobotModel& robot, size_t f) {
  const std::string side = f == 0 ? "left" : "right";
  AnkleJoints a;
  for (const robot::JointInfo& j : robot.joints()) {
    if (j.name == side + "_ankle_pitch_joint") {
      a.pitch = j.qpos_adr;
      a.pitch_lower = j.lower;
      a.pitch_upper = j.upper;
    } else if (j.name == side + "_ankle_roll_joint") {
      a.roll = j.qpos_adr;
      a.roll_lower = j.lower;
      a.roll_upper = j.upper;
    }
  }
  if (a.pitch < 0 || a.roll < 0) Fail("{}: no {}_ankle_pitch/roll_joint", robot.path(), side);
  return a;
}

// Clamps a change `d` of a joint at `q` so that q + d stays `margin` inside [lower, upper]
// (never past 0: a joint already beyond the margin is not pushed further).
double ClampJointChange(double d, double q, double lower, double upper, double margin) {
  const double lo = std::min(0.0, lower + margin - q), hi = std::max(0.0, upper - margin - q);
  return std::clamp(d, lo, hi);
}

FeetPlan PlanFeet(const std::vector<FrameKin>& ref, const std::vector<Eigen::VectorXd>& ref_q,
                  const robot::RobotModel& robot, const Kinematics& kin, double fps,
                  const FilterOptions& options) {
  const int frames = static_cast<int>(ref.size());
  const StanceOptions& so = options.stance;
  FeetPlan plan;
  for (size_t f = 0; f < 2; ++f) {
    Eigen::VectorXd height(frames), speed(frames);
    for (int t = 0; t < frames; ++t) {
      height[t] = LowestCorner(kin.foot(f), ref[U(t)].sole[f], ref[U(t)].sole_rot[f]);
      // A strongly tilted sole (heel strike, toe-off) is not flattened: it counts as swing.
      if (std::acos(std::clamp(ref[U(t)].sole_rot[f](2, 2), -1.0, 1.0)) > so.max_tilt) {
        height[t] = std::numeric_limits<double>::infinity();
      }
      // Horizontal speed of the lowest sole corner (as feasibility::ScoreClip measures it), or
      // of the fastest corner (a foot pivoting about one corner then counts as moving).
      const int a = std::max(0, t - 1), b = std::min(frames - 1, t + 1);
      speed[t] = 0.0;
      double lowest = std::numeric_limits<double>::infinity();
      for (const Vec3& c : kin.foot(f).corners) {
        const Vec3 now = ref[U(t)].sole[f] + ref[U(t)].sole_rot[f] * c;
        const Vec3 dp = (ref[U(b)].sole[f] + ref[U(b)].sole_rot[f] * c) -
                        (ref[U(a)].sole[f] + ref[U(a)].sole_rot[f] * c);
        const double v = b > a ? std::hypot(dp.x(), dp.y()) * fps / (b - a) : 0.0;
        if (so.fastest_corner) {
          speed[t] = std::max(speed[t], v);
        } else if (now.z() < lowest) {
          lowest = now.z();
          speed[t] = v;
        }
      }
    }
    plan.stance[f] = CleanFlags(HysteresisFlags(height, speed, so.enter_height, so.exit_height,
                                                so.enter_speed, so.exit_speed),
                                so.min_stance_frames, so.min_swing_frames);
    const std::vector<Segment> segments = Segments(plan.stance[f]);
    plan.segments[f] = static_cast<int>(segments.size());
    plan.pos[f].resize(U(frames));
    plan.rot[f].resize(U(frames));
    if (!options.clean_feet) {
      for (int t = 0; t < frames; ++t) {
        plan.pos[f][U(t)] = ref[U(t)].sole[f];
        plan.rot[f][U(t)] = ref[U(t)].sole_rot[f];
      }
      continue;
    }
    // Corrections on the stance frames: position (3) and rotation vector (3), world frame.
    Eigen::MatrixXd corr = Eigen::MatrixXd::Zero(frames, 6);
    // Each segment's first and last sole target (the swing blends into and out of them).
    std::vector<Vec3> first_pos, last_pos;
    std::vector<Mat3> first_rot, last_rot;
    const AnkleJoints ankle = FindAnkle(robot, f);
    for (const Segment& s : segments) {
      Eigen::Vector2d xy = Eigen::Vector2d::Zero();
      double sin_sum = 0.0, cos_sum = 0.0;
      const int first = s.begin, last = so.anchor_mean ? s.end : s.begin + 1;
      for (int t = first; t < last; ++t) {
        xy += ref[U(t)].sole[f].head<2>();
        const double yaw = Yaw(ref[U(t)].sole_rot[f]);
        sin_sum += std::sin(yaw);
        cos_sum += std::cos(yaw);
      }
      xy /= (last - first);
      const Vec3 target(xy.x(), xy.y(), 0.0);
      const Mat3 target_rot =
          Eigen::AngleAxisd(std::atan2(sin_sum, cos_sum), Vec3::UnitZ()).toRotationMatrix();
      for (int t = s.begin; t < s.end; ++t) {
        const Mat3& ref_rot = ref[U(t)].sole_rot[f];
        Mat3 rot = target_rot;
        if (so.ankle_limited) {
          // The flattening in the sole frame: its x (roll) and y (pitch) parts are what the
          // ankle roll and pitch joints must add; they are limited to what the joints can reach
          // (the rest of the reference tilt is kept), the yaw part is left to the hips.
          Vec3 local = RotationVector(ref_rot.transpose() * target_rot);
          const Eigen::VectorXd& q = ref_q[U(t)];
          local.x() = ClampJointChange(local.x(), q[ankle.roll], ankle.roll_lower, ankle.roll_upper,
                                       so.ankle_margin);
          local.y() = ClampJointChange(local.y(), q[ankle.pitch], ankle.pitch_lower,
                                       ankle.pitch_upper, so.ankle_margin);
          rot = ref_rot * FromRotationVector(local);
        }
        // The sole's lowest corner on the floor (z = 0 for a flat sole).
        Vec3 pos = target;
        pos.z() -= LowestCorner(kin.foot(f), pos, rot);
        corr.block<1, 3>(t, 0) = (pos - ref[U(t)].sole[f]).transpose();
        corr.block<1, 3>(t, 3) = RotationVector(rot * ref_rot.transpose()).transpose();
        if (t == s.begin) {
          first_pos.push_back(pos);
          first_rot.push_back(rot);
        }
        if (t == s.end - 1) {
          last_pos.push_back(pos);
          last_rot.push_back(rot);
        }
      }
    }
    // The swing trajectory: the reference plus the blended corrections; near a stance it is
    // blended, as a pose, into the stance anchor (zero sole velocity at touch-down and lift-off:
    // a correction that is constant at the stance end would stop a moving foot in one frame).
    const Eigen::MatrixXd blended = BlendCorrections(segments, corr, so.blend_frames);
    const FadeWeights fades = SegmentFades(segments, frames, so.blend_frames);
    for (int t = 0; t < frames; ++t) {
      const Vec3 dp = blended.block<1, 3>(t, 0).transpose();
      const Vec3 dr = blended.block<1, 3>(t, 3).transpose();
      Vec3 p = ref[U(t)].sole[f] + dp;
      Mat3 r = FromRotationVector(dr) * ref[U(t)].sole_rot[f];
      if (!plan.stance[f][U(t)]) {
        Vec3 pose_dp = Vec3::Zero(), pose_dr = Vec3::Zero();
        if (fades.prev[U(t)] >= 0 && fades.w_prev[U(t)] > 0) {
          const size_t a = U(fades.prev[U(t)]);
          pose_dp += fades.w_prev[U(t)] * (last_pos[a] - p);
          pose_dr += fades.w_prev[U(t)] * RotationVector(last_rot[a] * r.transpose());
        }
        if (fades.next[U(t)] >= 0 && fades.w_next[U(t)] > 0) {
          const size_t b = U(fades.next[U(t)]);
          pose_dp += fades.w_next[U(t)] * (first_pos[b] - p);
          pose_dr += fades.w_next[U(t)] * RotationVector(first_rot[b] * r.transpose());
        }
        p += pose_dp;
        r = FromRotationVector(pose_dr) * r;
        const double low = LowestCorner(kin.foot(f), p, r);
        if (low < so.swing_clearance) p.z() += so.swing_clearance - low;
      } else {
        p.z() -= LowestCorner(kin.foot(f), p, r);  // exactly on the floor
      }
      plan.pos[f][U(t)] = p;
      plan.rot[f][U(t)] = r;
      plan.max_correction = std::max(plan.max_correction, (p - ref[U(t)].sole[f]).norm());
      plan.max_rotation =
          std::max(plan.max_rotation, RotationVector(r * ref[U(t)].sole_rot[f].transpose()).norm());
    }
  }
  return plan;
}

// The hands: per frame, the wrist-link origin target and whether the hand holds the box.
struct HandsPlan {
  std::array<std::vector<bool>, 2> hold;
  std::array<std::vector<Vec3>, 2> origin;
  std::array<std::vector<Quat>, 2> rot;  // reference orientation (held while holding)
  // 1 where the hand is free, 0 while it holds, smooth in between: how much of the CoM offset
  // the hand target follows (a free hand moves with the body, a holding one stays on the box).
  std::array<std::vector<double>, 2> follow;
  double max_correction = 0.0;
};

// A box face: the axis of its outward normal (box frame) and the sign.
struct Face {
  int axis = 0;
  double sign = 1.0;
};

// The collision-geom centre of hand h at a frame.
Vec3 HandProbe(const Kinematics& kin, size_t h, const FrameKin& k) {
  return k.hand_origin[h] + k.hand_rot[h] * kin.hand_probe(h);
}

// The face whose outward normal points to the hand: the largest coordinate of the hand in box
// coordinates, normalised by the half size.
Face NearestFace(const Vec3& probe, const Vec3& centre, const Quat& box_rot, const Vec3& size) {
  const Vec3 local = box_rot.toRotationMatrix().transpose() * (probe - centre);
  Face face;
  double best = -1.0;
  for (int i = 0; i < 3; ++i) {
    const double v = std::abs(local[i]) / (0.5 * size[i]);
    if (v > best) {
      best = v;
      face = {i, local[i] >= 0 ? 1.0 : -1.0};
    }
  }
  return face;
}

// The wrist-link origin that puts hand h's collision box on `face` of the box at a frame
// (reference orientation kept), `squeeze` inside the face.
Vec3 HandOnFace(const Kinematics& kin, size_t h, const FrameKin& ref, const Vec3& centre,
                const Quat& box_rot, const Face& face, const Vec3& size, const HandOptions& ho) {
  const Mat3 rb = box_rot.toRotationMatrix();
  const Mat3& rh = ref.hand_rot[h];
  const Vec3 local = rb.transpose() * (HandProbe(kin, h, ref) - centre);
  const Vec3 half = 0.5 * size;
  const Vec3 hs = kin.HandHalfSize(h);
  // The hand box's half extent along a world direction (support function).
  auto extent_along = [&](const Vec3& dir) {
    const Vec3 d = rh.transpose() * dir;
    return std::abs(d.x()) * hs.x() + std::abs(d.y()) * hs.y() + std::abs(d.z()) * hs.z();
  };
  Vec3 on_face = Vec3::Zero();
  on_face[face.axis] = face.sign * half[face.axis];
  for (int i = 0; i < 3; ++i) {
    if (i == face.axis) continue;
    // Side faces: on the face's vertical centre line, at the hand's height; top and bottom
    // faces: where the hand is. Clamped so that the whole hand stays face_margin inside the
    // face's edges (otherwise it would press on an edge).
    const bool keep = face.axis == 2 || i == 2;
    const double limit = std::max(0.0, half[i] - extent_along(rb.col(i)) - ho.face_margin);
    on_face[i] = keep ? std::clamp(local[i], -limit, limit) : 0.0;
  }
  const Vec3 normal = rb.col(face.axis) * face.sign;
  const double extent = extent_along(normal);
  const Vec3 probe_target = centre + rb * on_face + normal * (extent - ho.squeeze);
  return probe_target - rh * kin.hand_probe(h);
}

HandsPlan PlanHands(const motion::Clip& clip, const std::vector<FrameKin>& ref,
                    const Kinematics& kin, const FilterOptions& options,
                    const std::optional<tasks::BoxSpec>& box) {
  const int frames = static_cast<int>(ref.size());
  HandsPlan plan;
  const bool active = options.hands_on_box && clip.has_object();
  const std::optional<Vec3> meta = motion::ReadObjectProperties(clip, "filter").size;
  const Vec3 size = box ? box->size : meta ? *meta : options.scoring.box_size;
  const Vec3 detect = meta ? *meta : size;
  const HandOptions& ho = options.hands;
  for (size_t h = 0; h < 2; ++h) {
    plan.origin[h].resize(U(frames));
    plan.rot[h].resize(U(frames));
    plan.hold[h].assign(U(frames), false);
    plan.follow[h].assign(U(frames), 1.0);
    for (int t = 0; t < frames; ++t) {
      plan.origin[h][U(t)] = ref[U(t)].hand_origin[h];
      plan.rot[h][U(t)] = Quat(ref[U(t)].hand_rot[h]);
    }
    if (!active) continue;
    std::vector<bool> near(U(frames));
    for (int t = 0; t < frames; ++t) {
      const Vec3 probe = HandProbe(kin, h, ref[U(t)]);
      near[U(t)] = tasks::PointBoxDistance(probe, clip.ObjectPos(t), clip.ObjectQuat(t), detect) <=
                   ho.hold_distance;
    }
    plan.hold[h] = CleanFlags(near, ho.min_hold_frames, ho.min_hold_frames);
    const std::vector<Segment> segments = Segments(plan.hold[h]);
    Eigen::MatrixXd corr = Eigen::MatrixXd::Zero(frames, 3);
    for (const Segment& s : segments) {
      // One face per hold (the one most frames of the hold are nearest to): a per-frame choice
      // would jump between faces when the hand is near an edge.
      std::array<int, 6> votes{};
      for (int t = s.begin; t < s.end; ++t) {
        const Face f = NearestFace(HandProbe(kin, h, ref[U(t)]), clip.ObjectPos(t),
                                   clip.ObjectQuat(t), detect);
        ++votes[U(2 * f.axis + (f.sign > 0 ? 1 : 0))];
      }
      const int best =
          static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
      const Face face{best / 2, best % 2 ? 1.0 : -1.0};
      for (int t = s.begin; t < s.end; ++t) {
        const Vec3 target =
            HandOnFace(kin, h, ref[U(t)], clip.ObjectPos(t), clip.ObjectQuat(t), face, size, ho);
        corr.row(t) = (target - ref[U(t)].hand_origin[h]).transpose();
      }
    }
    const Eigen::MatrixXd blended = BlendCorrections(segments, corr, ho.blend_frames);
    const FadeWeights fades = SegmentFades(segments, frames, ho.blend_frames);
    for (int t = 0; t < frames; ++t) {
      plan.follow[h][U(t)] = 1.0 - std::max(fades.w_prev[U(t)], fades.w_next[U(t)]);
      plan.origin[h][U(t)] += blended.row(t).transpose();
      plan.max_correction = std::max(plan.max_correction, blended.row(t).norm());
    }
  }
  return plan;
}

// The support polygon of the cleaned stance feet at frame t (empty in flight).
balance::Polygon Support(const FeetPlan& feet, const Kinematics& kin, int t) {
  std::vector<balance::Point2> points;
  for (size_t f = 0; f < 2; ++f) {
    if (!feet.stance[f][U(t)]) continue;
    for (const Vec3& c : kin.foot(f).corners) {
      const Vec3 p = feet.pos[f][U(t)] + feet.rot[f][U(t)] * c;
      points.emplace_back(p.x(), p.y());
    }
  }
  return balance::ConvexHull(points);
}

// Centred moving average of qpos trajectories over `window` frames (shrunk at the ends), in the
// tangent space of each frame (the free joint's quaternion is averaged properly).
std::vector<Eigen::VectorXd> SmoothQpos(const mjModel* m, const std::vector<Eigen::VectorXd>& q,
                                        int window) {
  const int half = std::max(0, (window - 1) / 2);
  const int n = static_cast<int>(q.size());
  std::vector<Eigen::VectorXd> out(q.size());
  Eigen::VectorXd v(m->nv), sum(m->nv);
  for (int t = 0; t < n; ++t) {
    const int lo = std::max(0, t - half), hi = std::min(n - 1, t + half);
    sum.setZero();
    for (int s = lo; s <= hi; ++s) {
      mj_differentiatePos(m, v.data(), 1.0, q[U(t)].data(), q[U(s)].data());
      sum += v;
    }
    sum /= (hi - lo + 1);
    out[U(t)] = q[U(t)];
    mj_integratePos(m, out[U(t)].data(), sum.data(), 1.0);
  }
  return out;
}

// Centred moving average over `window` frames (shrunk at the ends).
balance::Trajectory2 Smooth(const balance::Trajectory2& x, int window) {
  const int half = std::max(0, (window - 1) / 2);
  const int n = static_cast<int>(x.rows());
  balance::Trajectory2 out(n, 2);
  for (int t = 0; t < n; ++t) {
    const int lo = std::max(0, t - half), hi = std::min(n - 1, t + half);
    out.row(t) = x.middleRows(lo, hi - lo + 1).colwise().mean();
  }
  return out;
}

// The largest |q[t+1] - 2 q[t] + q[t-1]| fps^2 over the joints, its joint column and frame.
struct JointAcceleration {
  double value = 0.0;
  int joint = 0, frame = 0;
};
JointAcceleration MaxJointAcceleration(const motion::Clip& clip) {
  JointAcceleration out;
  const double fps2 = clip.fps * clip.fps;
  for (int t = 1; t + 1 < clip.frames(); ++t) {
    for (Eigen::Index j = 0; j < clip.joint_pos.cols(); ++j) {
      const double a = std::abs(clip.joint_pos(t + 1, j) - 2.0 * clip.joint_pos(t, j) +
                                clip.joint_pos(t - 1, j)) *
                       fps2;
      if (a > out.value) out = {a, static_cast<int>(j), t};
    }
  }
  return out;
}

nlohmann::json SummaryJson(const feasibility::FeasibilitySummary& s) {
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"frames", s.frames},
          {"infeasible_frames", s.infeasible_frames},
          {"flight_frames", s.flight_frames},
          {"single_support_frames", s.single_support_frames},
          {"double_support_frames", s.double_support_frames},
          {"zmp_outside_frames", s.zmp_outside_frames},
          {"zmp_outside_single_support_frames", s.zmp_outside_single_support_frames},
          {"zmp_outside_margin_frames", s.zmp_outside_margin_frames},
          {"mean_zmp_outside", finite(s.mean_zmp_outside)},
          {"max_zmp_outside", finite(s.max_zmp_outside)},
          {"mean_residual_force", s.mean_residual_force},
          {"max_residual_force", s.max_residual_force},
          {"mean_residual_moment", s.mean_residual_moment},
          {"max_residual_moment", s.max_residual_moment},
          {"max_sliding", s.max_sliding},
          {"total_sliding", s.total_sliding},
          {"max_penetration", s.max_penetration},
          {"max_torque_excess", s.max_torque_excess}};
}

}  // namespace

nlohmann::json FilterReport::ToJson() const {
  nlohmann::json j;
  j["before"] = SummaryJson(before);
  j["after"] = SummaryJson(after);
  j["stance_segments"] = {{"left", left_stance_segments}, {"right", right_stance_segments}};
  j["stance_frames"] = {{"left", left_stance_frames}, {"right", right_stance_frames}};
  j["hold_frames"] = {{"left", left_hold_frames}, {"right", right_hold_frames}};
  j["max_foot_correction"] = max_foot_correction;
  j["max_foot_rotation"] = max_foot_rotation;
  j["max_com_shift"] = max_com_shift;
  j["max_hand_correction"] = max_hand_correction;
  j["ik_failed_frames"] = ik_failed_frames;
  j["ik_max_residual"] = ik_max_residual;
  j["ik_failures"] = ik_failures;
  j["iterations_run"] = iterations_run;
  j["best_iteration"] = best_iteration;
  j["max_joint_acceleration"] = {{"before", max_joint_acceleration_before},
                                 {"after", max_joint_acceleration_after},
                                 {"joint", max_joint_acceleration_joint},
                                 {"frame", max_joint_acceleration_frame}};
  j["com_height"] = com_height;
  j["wall_s"] = wall_s;
  nlohmann::json passes_json = nlohmann::json::array();
  for (const PassStats& p : passes) {
    passes_json.push_back(
        {{"zmp_outside_frames", p.zmp_outside_frames},
         {"zmp_outside_single_support_frames", p.zmp_outside_single_support_frames},
         {"mean_zmp_outside", p.mean_zmp_outside},
         {"max_com_shift", p.max_com_shift},
         {"ik_failed_frames", p.ik_failed_frames}});
  }
  j["passes"] = passes_json;
  return j;
}

FilterResult FilterReference(const motion::Clip& reference, const robot::RobotModel& robot,
                             const FilterOptions& options,
                             const std::optional<tasks::BoxSpec>& box) {
  const auto start = std::chrono::steady_clock::now();
  const int frames = reference.frames();
  if (frames < 2) Fail("filter: the clip has {} frame(s); at least 2 are needed", frames);
  if (!(reference.fps > 0)) Fail("filter: fps {} is not positive", reference.fps);
  feasibility::FeasibilityOptions scoring = options.scoring;
  if (box) {
    scoring.box_size = box->size;
    scoring.box_mass = box->mass;
  }
  const std::string source = reference.metadata.count("source") ? reference.metadata.at("source")
                                                                : std::string("reference clip");

  FilterReport report;
  report.before = feasibility::ScoreClip(reference, robot, scoring, source).summary;

  const Kinematics kin(robot);
  std::vector<Eigen::VectorXd> ref_q(U(frames));
  std::vector<FrameKin> ref(U(frames));
  for (int t = 0; t < frames; ++t) {
    ref_q[U(t)] = kinematics::ClipFrameQpos(robot, reference, t);
    ref[U(t)] = kin.At(ref_q[U(t)]);
  }

  // Stages 1 and 4: the feet and hands targets (from the reference alone).
  const FeetPlan feet = PlanFeet(ref, ref_q, robot, kin, reference.fps, options);
  const HandsPlan hands = PlanHands(reference, ref, kin, options, box);
  report.left_stance_segments = feet.segments[0];
  report.right_stance_segments = feet.segments[1];
  report.left_stance_frames =
      static_cast<int>(std::count(feet.stance[0].begin(), feet.stance[0].end(), true));
  report.right_stance_frames =
      static_cast<int>(std::count(feet.stance[1].begin(), feet.stance[1].end(), true));
  report.left_hold_frames =
      static_cast<int>(std::count(hands.hold[0].begin(), hands.hold[0].end(), true));
  report.right_hold_frames =
      static_cast<int>(std::count(hands.hold[1].begin(), hands.hold[1].end(), true));
  report.max_foot_correction = feet.max_correction;
  report.max_foot_rotation = feet.max_rotation;
  report.max_hand_correction = hands.max_correction;

  kinematics::IkOptions ik_options;
  ik_options.max_iterations = options.ik.max_iterations;
  const kinematics::WholeBodyIk ik(robot, ik_options);
  const IkWeights& w = options.ik;

  // The IK problem of frame t. pelvis_shift: the root (and the waist) are locked where the
  // caller puts them, the legs reach the feet and the arms the hands; otherwise whole-body IK
  // with a CoM xy target. tolerances[t][i] is the option tolerance of target i of frame t (the
  // solver itself runs every target to kSolveTolerance).
  const bool pelvis_shift = w.pelvis_shift;
  std::vector<std::vector<double>> tolerances(U(frames));
  auto build = [&](int t, const balance::Trajectory2& com_xy) {
    kinematics::IkProblem p;
    std::vector<double>& tol = tolerances[U(t)];
    tol.clear();
    auto add = [&](kinematics::Target target, double tolerance) {
      target.tolerance = kSolveTolerance;
      p.targets.push_back(std::move(target));
      tol.push_back(tolerance);
    };
    for (size_t f = 0; f < 2; ++f) {
      add(kinematics::Target::SitePosition(kFootSites[f], feet.pos[f][U(t)], w.foot_weight),
          w.foot_position_tolerance);
      add(kinematics::Target::SiteOrientation(kFootSites[f], Quat(feet.rot[f][U(t)]),
                                              w.foot_weight),
          w.foot_orientation_tolerance);
    }
    if (!pelvis_shift) {
      add(kinematics::Target::ComXY(com_xy.row(t).transpose(), w.com_weight), w.com_tolerance);
    }
    for (size_t h = 0; h < 2; ++h) {
      const bool hold = hands.hold[h][U(t)];
      // A free hand follows the CoM offset (it moves with the body).
      Vec3 origin = hands.origin[h][U(t)];
      if (!pelvis_shift) {
        origin.head<2>() +=
            hands.follow[h][U(t)] * (com_xy.row(t).transpose() - ref[U(t)].com.head<2>());
      }
      add(kinematics::Target::BodyPosition(kin.hand_body(h), origin,
                                           hold ? w.hold_weight : w.hand_weight),
          hold ? w.hold_tolerance : w.hand_tolerance);
      // Without it the wrist yaw is free (the target is the wrist yaw link's origin).
      if (w.hand_orientation_weight > 0) {
        add(kinematics::Target::BodyOrientation(kin.hand_body(h), hands.rot[h][U(t)],
                                                w.hand_orientation_weight),
            w.orientation_tolerance);
      }
    }
    if (!pelvis_shift && w.orientation_weight > 0) {
      add(kinematics::Target::BodyOrientation(kPelvis, ref[U(t)].pelvis, w.orientation_weight),
          w.orientation_tolerance);
      add(kinematics::Target::BodyOrientation(kTorso, ref[U(t)].torso, w.orientation_weight),
          w.orientation_tolerance);
    }
    p.posture_weight = w.posture_weight;
    return p;
  };
  // Locked in pelvis_shift mode: the root's x, y and orientation (its height is free, so the
  // legs can reach the cleaned feet) and, with lock_waist, the waist.
  std::vector<int> locked = ik.RootDofs();
  locked.erase(locked.begin() + 2);  // z
  std::vector<int> waist_qpos;
  for (const robot::JointInfo& j : robot.joints()) {
    if (w.lock_waist && j.name.rfind("waist_", 0) == 0) {
      locked.push_back(j.dof_adr);
      waist_qpos.push_back(j.qpos_adr);
    }
  }
  const int base = robot.BaseQposAdr();
  // One IK pass: CoM xy targets (whole body) or root xy offsets (pelvis_shift), frame by frame,
  // warm-started from the previous frame, the reference frame as the posture reference.
  auto solve = [&](const balance::Trajectory2& com_xy, const balance::Trajectory2& root_offset) {
    kinematics::ClipIkResult out;
    out.clip = reference;
    Eigen::VectorXd warm;
    const mjModel* m = robot.model();
    Eigen::VectorXd offset(m->nv);
    for (int t = 0; t < frames; ++t) {
      kinematics::IkProblem p = build(t, com_xy);
      Eigen::VectorXd posture = ref_q[U(t)];
      if (t > 0 && w.posture_memory > 0) {
        // The previous solution's offset from its reference frame, carried to this frame.
        mj_differentiatePos(m, offset.data(), 1.0, ref_q[U(t - 1)].data(), warm.data());
        offset *= w.posture_memory;
        mj_integratePos(m, posture.data(), offset.data(), 1.0);
      }
      Eigen::VectorXd init = t == 0 ? ref_q[U(t)] : warm;
      if (pelvis_shift) {
        posture.segment<7>(base) = ref_q[U(t)].segment<7>(base);
        posture.segment<2>(base) += root_offset.row(t).transpose();
        init.segment<2>(base) = posture.segment<2>(base);
        init.segment<4>(base + 3) = posture.segment<4>(base + 3);
        for (int a : waist_qpos) init[a] = posture[a];
        p.locked_dofs = locked;
      }
      p.posture_reference = posture;
      kinematics::IkResult r = ik.Solve(p, init);
      warm = r.qpos;
      out.frames.push_back(std::move(r));
    }
    // Smoothing (whole-body mode): the solutions low-passed, then every frame re-solved from its
    // smoothed pose with the smoothed pose as the posture reference, so that the feet, the CoM
    // and the hands are back on their targets while the rest stays smooth.
    if (!pelvis_shift && options.smoothing.window > 1) {
      std::vector<Eigen::VectorXd> q(U(frames));
      for (int t = 0; t < frames; ++t) q[U(t)] = out.frames[U(t)].qpos;
      for (int k = 0; k < options.smoothing.repeat; ++k) {
        q = SmoothQpos(robot.model(), q, options.smoothing.window);
      }
      for (int t = 0; t < frames; ++t) {
        kinematics::IkProblem p = build(t, com_xy);
        p.posture_reference = q[U(t)];
        p.posture_weight = options.smoothing.posture_weight;
        out.frames[U(t)] = ik.Solve(p, q[U(t)]);
      }
    }
    for (int t = 0; t < frames; ++t) {
      const kinematics::IkResult& r = out.frames[U(t)];
      kinematics::SetClipFrame(robot, r.qpos, out.clip, t);
      if (!r.converged) ++out.failed_frames;
      out.max_residual = std::max(out.max_residual, r.MaxResidual());
    }
    if (reference.has_bodies()) motion::ComputeForwardKinematics(robot.model(), out.clip);
    return out;
  };
  // Frames with a target beyond its option tolerance, and the first few of them in words.
  struct Failures {
    int frames = 0;
    double max_residual = 0.0;
    std::string text;
  };
  auto failures = [&](const kinematics::ClipIkResult& r) {
    Failures out;
    for (int t = 0; t < frames; ++t) {
      std::string line;
      const std::vector<kinematics::TargetResidual>& res = r.frames[U(t)].residuals;
      for (size_t i = 0; i < res.size(); ++i) {
        out.max_residual = std::max(out.max_residual, res[i].value);
        if (res[i].value <= tolerances[U(t)][i]) continue;
        line += fmt::format("{}{} {:.4f} {} (tolerance {})", line.empty() ? "" : ", ", res[i].label,
                            res[i].value, res[i].unit(), tolerances[U(t)][i]);
      }
      if (line.empty()) continue;
      if (++out.frames <= 5) out.text += fmt::format("frame {}: {}\n", t, line);
    }
    if (out.frames > 5) out.text += fmt::format("... and {} more frames\n", out.frames - 5);
    return out;
  };

  balance::Trajectory2 com_target(frames, 2);
  double mean_height = 0.0;
  for (int t = 0; t < frames; ++t) {
    com_target.row(t) = ref[U(t)].com.head<2>().transpose();
    mean_height += ref[U(t)].com.z() / frames;
  }
  report.com_height = options.preview.com_height > 0 ? options.preview.com_height : mean_height;

  // Passes are planned and compared by their ZMPs alone (each frame's ZMP, the frames outside
  // the support and the mean distance outside), which come from the required wrench and the
  // stance soles, not from the contact-wrench NNLS. So every pass is scored with the coarsest
  // friction pyramid (3 edges instead of 8: the NNLS is most of a score's cost; such a score
  // costs about a sixth of a full one on the demo) and the kept pass once more in full at the
  // end; the output is the same as with full scores throughout. A lone pass (no ZMP
  // correction) is scored in full at once.
  feasibility::FeasibilityOptions zmp_scoring = scoring;
  zmp_scoring.pyramid.edges = 3;
  const bool more_passes = options.correct_zmp && options.preview.iterations > 0;
  struct Pass {
    kinematics::ClipIkResult ik;
    feasibility::FeasibilityReport score;
    Failures failed;
    bool full_score = false;  // scored with `scoring` (else with `zmp_scoring`)
  };
  auto run_pass = [&](const balance::Trajectory2& targets, const balance::Trajectory2& offsets,
                      double com_shift, bool full_score) {
    Pass pass{solve(targets, offsets), {}, {}, full_score};
    pass.failed = failures(pass.ik);
    pass.score =
        feasibility::ScoreClip(pass.ik.clip, robot, full_score ? scoring : zmp_scoring, source);
    PassStats stats;
    stats.zmp_outside_frames = pass.score.summary.zmp_outside_frames;
    stats.zmp_outside_single_support_frames = pass.score.summary.zmp_outside_single_support_frames;
    stats.mean_zmp_outside = pass.score.summary.mean_zmp_outside;
    stats.max_com_shift = com_shift;
    stats.ik_failed_frames = pass.failed.frames;
    report.passes.push_back(stats);
    return pass;
  };
  // Fewer IK failures first (a failed frame is a jump in the joint trajectories), then fewer
  // ZMP-outside frames, then the smaller mean distance outside.
  auto better = [](const Pass& a, const Pass& b) {
    if (a.failed.frames != b.failed.frames) return a.failed.frames < b.failed.frames;
    const feasibility::FeasibilitySummary &sa = a.score.summary, &sb = b.score.summary;
    if (sa.zmp_outside_frames != sb.zmp_outside_frames) {
      return sa.zmp_outside_frames < sb.zmp_outside_frames;
    }
    return sa.mean_zmp_outside < sb.mean_zmp_outside;
  };

  // Pass 0: feet and hands only, the CoM xy kept where the reference has it.
  balance::Trajectory2 root_offset = balance::Trajectory2::Zero(frames, 2);
  Pass current = run_pass(com_target, root_offset, 0.0, !more_passes);
  Pass best = current;
  int best_index = 0;
  if (options.correct_zmp) {
    balance::PreviewParams params;
    params.dt = 1.0 / reference.fps;
    params.com_height = report.com_height;
    params.preview_time = options.preview.preview_time;
    params.qe = options.preview.qe;
    params.r = options.preview.r;
    const balance::PreviewController preview(params);
    for (int it = 1; it <= options.preview.iterations; ++it) {
      // ZMP target and the correction it asks for (zero without stance or without a ZMP).
      balance::Trajectory2 correction = balance::Trajectory2::Zero(frames, 2);
      std::vector<bool> supported(U(frames), false);
      for (int t = 0; t < frames; ++t) {
        const feasibility::FrameFeasibility& fr = current.score.frames[U(t)];
        const balance::Polygon polygon = Support(feet, kin, t);
        if (polygon.empty() || !fr.has_zmp) continue;
        supported[U(t)] = true;
        const balance::Point2 target =
            balance::Project(polygon, fr.zmp, options.zmp.support_margin);
        Eigen::Vector2d c = target - fr.zmp;
        if (c.norm() > options.zmp.max_correction) c *= options.zmp.max_correction / c.norm();
        correction.row(t) = c.transpose();
      }
      correction = Smooth(correction, options.zmp.smooth_frames);
      for (int t = 0; t < frames; ++t) {
        if (!supported[U(t)]) correction.row(t).setZero();
      }
      // The CoM offset whose cart-table ZMP is the correction.
      const balance::ComTrajectory offset = preview.Filter(correction);
      double shift = 0.0;
      for (int t = 0; t < frames; ++t) {
        const Eigen::VectorXd q = kinematics::ClipFrameQpos(robot, current.ik.clip, t);
        const Vec3 com = kin.At(q).com;
        Eigen::Vector2d dc = options.preview.gain * offset.pos.row(t).transpose();
        // The target stays within max_com_shift of the reference CoM.
        const Eigen::Vector2d ref_com = ref[U(t)].com.head<2>();
        const Eigen::Vector2d total = com.head<2>() + dc - ref_com;
        const double limit = options.preview.max_com_shift;
        if (total.norm() > limit) dc = ref_com + total * (limit / total.norm()) - com.head<2>();
        com_target.row(t) = (com.head<2>() + dc).transpose();
        root_offset.row(t) += dc.transpose();
        shift = std::max(shift, dc.norm());
      }
      current = run_pass(com_target, root_offset, shift, false);
      report.iterations_run = it;
      if (better(current, best)) {
        best = current;
        best_index = it;
      }
    }
  }
  report.best_iteration = best_index;
  if (!best.full_score) {
    best.score = feasibility::ScoreClip(best.ik.clip, robot, scoring, source);
  }
  report.after = best.score.summary;
  report.ik_failed_frames = best.failed.frames;
  report.ik_max_residual = best.failed.max_residual;
  report.ik_failures = best.failed.text;

  motion::Clip out = std::move(best.ik.clip);
  for (int t = 0; t < frames; ++t) {
    const Vec3 com = kin.At(kinematics::ClipFrameQpos(robot, out, t)).com;
    report.max_com_shift =
        std::max(report.max_com_shift, (com.head<2>() - ref[U(t)].com.head<2>()).norm());
  }

  const JointAcceleration acc_before = MaxJointAcceleration(reference);
  const JointAcceleration acc_after = MaxJointAcceleration(out);
  report.max_joint_acceleration_before = acc_before.value;
  report.max_joint_acceleration_after = acc_after.value;
  report.max_joint_acceleration_frame = acc_after.frame;
  report.max_joint_acceleration_joint =
      acc_after.joint < robot.joints().size() ? robot.joints()[acc_after.joint].name : "";

  // Stage 5: the contact schedule and the metadata.
  out.contact_names = FilterContactNames();
  out.contacts = motion::RowMatrix::Zero(frames, 4);
  for (int t = 0; t < frames; ++t) {
    out.contacts(t, 0) = feet.stance[0][U(t)] ? 1.0 : 0.0;
    out.contacts(t, 1) = feet.stance[1][U(t)] ? 1.0 : 0.0;
    out.contacts(t, 2) = hands.hold[0][U(t)] ? 1.0 : 0.0;
    out.contacts(t, 3) = hands.hold[1][U(t)] ? 1.0 : 0.0;
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.metadata["filtered"] = std::string("1");  // (not = "1": a GCC 12 -Wrestrict false positive)
  out.metadata["filter_zmp_outside_frames_before"] =
      std::to_string(report.before.zmp_outside_frames);
  out.metadata["filter_zmp_outside_frames_after"] = std::to_string(report.after.zmp_outside_frames);
  out.metadata["filter_max_com_shift"] = fmt::format("{:.4f}", report.max_com_shift);
  out.metadata["filter_max_foot_correction"] = fmt::format("{:.4f}", report.max_foot_correction);
  out.metadata["filter_max_hand_correction"] = fmt::format("{:.4f}", report.max_hand_correction);
  out.metadata["filter_ik_failed_frames"] = std::to_string(report.ik_failed_frames);
  out.metadata["filter_iterations"] = std::to_string(report.iterations_run);
  if (box) {
    out.metadata["filter_box_size"] =
        fmt::format("{} {} {}", box->size.x(), box->size.y(), box->size.z());
  }
  return FilterResult{std::move(out), std::move(report)};
}

}  // namespace dart::filter
