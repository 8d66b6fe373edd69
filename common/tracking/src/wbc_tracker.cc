#include "dart/tracking/wbc_tracker.h"

#include <algorithm>
#include <cmath>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/kinematics/clip_ik.h"
#include "dart/motion/finite_difference.h"
#include "dart/sim/contacts.h"

namespace dart::tracking {
namespace {

// Centred moving average over `half` frames each side (clamped at the ends).
motion::RowMatrix Smooth(const motion::RowMatrix& x, int half) {
  if (half <= 0 || x.rows() == 0) return x;
  motion::RowMatrix out(x.rows(), x.cols());
  const int t_max = static_cast<int>(x.rows()) - 1;
  for (int t = 0; t <= t_max; ++t) {
    const int a = std::max(0, t - half), b = std::min(t_max, t + half);
    out.row(t) = x.middleRows(a, b - a + 1).colwise().mean();
  }
  return out;
}

int ContactColumn(const motion::Clip& clip, const std::string& name) {
  for (size_t i = 0; i < clip.contact_names.size(); ++i) {
    if (clip.contact_names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

WbcTrackerOptions WbcTrackerOptions::FromConfig(const Config& section) {
  WbcTrackerOptions o;
  o.acceleration_window =
      section.GetDouble("acceleration_window", o.acceleration_window, Range::Between(0, 1));
  o.acceleration_scale =
      section.GetDouble("acceleration_scale", o.acceleration_scale, Range::Between(0, 1));
  o.stance_height = section.GetDouble("stance_height", o.stance_height, Range::Between(0, 0.3));
  o.stance_speed = section.GetDouble("stance_speed", o.stance_speed, Range::Between(0, 5));
  o.load_ramp = section.GetDouble("load_ramp", o.load_ramp, Range::Between(0, 1));
  o.hand_loads = section.GetBool("hand_loads", o.hand_loads);
  o.hand_forces = section.GetEnum("hand_forces", {"model", "measured"}, o.hand_forces);
  o.grip_depth = section.GetDouble("grip_depth", o.grip_depth, Range::Between(0, 0.1));
  o.hand_anchor = section.GetEnum("hand_anchor", {"box", "reference", "path"}, o.hand_anchor);
  o.grip_force = section.GetDouble("grip_force", o.grip_force, Range::Between(0, 200));
  o.filter = section.GetBool("filter", o.filter);
  o.filter_config = section.GetString("filter_config", o.filter_config);
  o.start_filtered = section.GetBool("start_filtered", o.start_filtered);
  if (o.filter) {
    const std::filesystem::path path = std::filesystem::path(o.filter_config).is_absolute()
                                           ? std::filesystem::path(o.filter_config)
                                           : ConfigPath(o.filter_config);
    o.filter_options = filter::FilterOptions::FromConfig(Config::Load(path.string()));
  }
  o.controller = control::WbcOptions::FromConfig(section);  // checks unknown keys
  return o;
}

WbcTracker::WbcTracker()
    : WbcTracker(WbcTrackerOptions::FromConfig(Config::Parse("{}", "<wbc defaults>"))) {}

WbcTracker::WbcTracker(WbcTrackerOptions options) : options_(std::move(options)) {}

void WbcTracker::Reset(const motion::Clip& raw_reference, int /*start_frame*/,
                       const sim::Scene& scene) {
  static const robot::RobotModel robot = robot::RobotModel::Load();
  filter_report_ = nlohmann::json();
  if (options_.filter) {
    std::optional<tasks::BoxSpec> box;
    if (scene.has_box()) {
      box = tasks::BoxSpec{scene.options().box_size, scene.options().box_mass,
                           scene.options().box_friction};
    }
    filter::FilterResult filtered =
        filter::FilterReference(raw_reference, robot, options_.filter_options, box);
    filter_report_ = filtered.report.ToJson();
    tracked_ = std::move(filtered.clip);
  } else {
    tracked_ = raw_reference;
  }
  const motion::Clip& reference = tracked_;
  if (controller_ == nullptr || model_ != scene.model()) {
    controller_ = std::make_unique<control::WholeBodyController>(scene.model(), scene.joints(),
                                                                 options_.controller);
    model_ = scene.model();
  }
  const int frames = reference.frames();
  const double fps = reference.fps;
  const int half = static_cast<int>(std::lround(options_.acceleration_window * fps / 2));

  // Stance and box-holding schedule: the reference's own contact columns, else the
  // feasibility score's detection.
  left_stance_.assign(static_cast<size_t>(frames), true);
  right_stance_.assign(static_cast<size_t>(frames), true);
  hands_on_box_.assign(static_cast<size_t>(frames), false);
  const int lf = ContactColumn(reference, "left_foot_floor");
  const int rf = ContactColumn(reference, "right_foot_floor");
  const int lh = ContactColumn(reference, "left_hand_box");
  const int rh = ContactColumn(reference, "right_hand_box");
  const bool own = lf >= 0 && rf >= 0;
  std::optional<feasibility::FeasibilityReport> score;
  if (!own || (reference.has_object() && (lh < 0 || rh < 0))) {
    feasibility::FeasibilityOptions fo;
    fo.stance_height = options_.stance_height;
    fo.stance_speed = options_.stance_speed;
    if (scene.has_box()) {
      fo.box_size = scene.options().box_size;
      fo.box_mass = scene.options().box_mass;
    }
    score = feasibility::ScoreClip(reference, robot, fo, "wbc reference");
  }
  for (int t = 0; t < frames; ++t) {
    const auto k = static_cast<size_t>(t);
    if (own) {
      left_stance_[k] = reference.contacts(t, lf) > 0.5;
      right_stance_[k] = reference.contacts(t, rf) > 0.5;
    } else {
      left_stance_[k] = score->frames[k].left_stance;
      right_stance_[k] = score->frames[k].right_stance;
    }
    if (reference.has_object()) {
      if (lh >= 0 && rh >= 0) {
        hands_on_box_[k] = reference.contacts(t, lh) > 0.5 && reference.contacts(t, rh) > 0.5;
      } else {
        hands_on_box_[k] = score->frames[k].left_hand && score->frames[k].right_hand;
      }
    }
  }

  // Velocities and smoothed accelerations.
  const motion::RowMatrix root_vel = motion::Differentiate(reference.root_pos, fps);
  const motion::RowMatrix root_acc = Smooth(motion::Differentiate(root_vel, fps), half);
  const motion::RowMatrix root_w = motion::AngularVelocities(reference.root_quat, fps);
  const motion::RowMatrix root_alpha = Smooth(motion::Differentiate(root_w, fps), half);
  const motion::RowMatrix dq = motion::Differentiate(reference.joint_pos, fps);
  const motion::RowMatrix ddq = Smooth(motion::Differentiate(dq, fps), half);
  motion::RowMatrix com(frames, 3);
  std::vector<std::array<Eigen::Vector3d, 2>> feet(static_cast<size_t>(frames));
  std::vector<std::array<Eigen::Quaterniond, 2>> feet_q(static_cast<size_t>(frames));
  hands_in_box_.assign(static_cast<size_t>(frames),
                       {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  motion::RowMatrix feet_pos(frames, 6), feet_quat(frames, 8), torso_quat(frames, 4);
  const mjModel* m = scene.model();
  Eigen::VectorXd qpos = Eigen::Map<const Eigen::VectorXd>(scene.data()->qpos, m->nq);
  const int root_adr = scene.ids().root_qpos;
  for (int t = 0; t < frames; ++t) {
    for (int i = 0; i < 3; ++i) qpos[root_adr + i] = reference.root_pos(t, i);
    for (int i = 0; i < 4; ++i) qpos[root_adr + 3 + i] = reference.root_quat(t, i);
    for (int j = 0; j < sim::kNumJoints; ++j) {
      const int jid = mj_name2id(m, mjOBJ_JOINT, scene.joints()[j].name.c_str());
      qpos[m->jnt_qposadr[jid]] = reference.joint_pos(t, j);
    }
    com.row(t) = controller_->Com(qpos).transpose();
    feet[static_cast<size_t>(t)] = controller_->FootPositions();
    feet_q[static_cast<size_t>(t)] = controller_->FootOrientations();
    const Eigen::Quaterniond tq = controller_->TorsoOrientation();
    if (reference.has_object()) {
      const std::array<Eigen::Vector3d, 2> hp = controller_->HandPositions();
      const Eigen::Quaterniond bq = reference.ObjectQuat(t);
      for (int h = 0; h < 2; ++h) {
        hands_in_box_[static_cast<size_t>(t)][static_cast<size_t>(h)] =
            bq.conjugate() * (hp[static_cast<size_t>(h)] - reference.ObjectPos(t));
      }
    }
    torso_quat.row(t) << tq.w(), tq.x(), tq.y(), tq.z();
    for (int f = 0; f < 2; ++f) {
      feet_pos.block<1, 3>(t, 3 * f) =
          feet[static_cast<size_t>(t)][static_cast<size_t>(f)].transpose();
      const Eigen::Quaterniond& q = feet_q[static_cast<size_t>(t)][static_cast<size_t>(f)];
      feet_quat.block<1, 4>(t, 4 * f) << q.w(), q.x(), q.y(), q.z();
    }
  }
  const motion::RowMatrix feet_vel = motion::Differentiate(feet_pos, fps);
  const motion::RowMatrix feet_w = motion::AngularVelocities(feet_quat, fps);
  const motion::RowMatrix torso_w = motion::AngularVelocities(torso_quat, fps);
  const motion::RowMatrix com_vel = motion::Differentiate(com, fps);
  const motion::RowMatrix com_acc = Smooth(motion::Differentiate(com_vel, fps), half);
  box_acc_.resize(0, 3);
  box_pos_.resize(0, 3);
  box_quat_.clear();
  box_mass_ = scene.has_box() ? m->body_mass[scene.ids().box_body] : 0.0;
  if (reference.has_object()) {
    box_acc_ =
        Smooth(motion::Differentiate(motion::Differentiate(reference.object_pos, fps), fps), half);
    box_pos_ = reference.object_pos;
    for (int t = 0; t < frames; ++t) box_quat_.push_back(reference.ObjectQuat(t));
  }
  // The reference box off the floor: its centre more than 1 cm above its resting height.
  box_airborne_.assign(static_cast<size_t>(frames), false);
  if (reference.has_object() && scene.has_box()) {
    const double rest = 0.5 * scene.options().box_size.z();
    for (int t = 0; t < frames; ++t) {
      box_airborne_[static_cast<size_t>(t)] = reference.object_pos(t, 2) > rest + 0.01;
    }
  }

  // Load ramps: frames since the stance began and until it ends (a stance that touches either
  // end of the clip is taken as lasting beyond it).
  auto loads = [&](const std::vector<bool>& stance) {
    std::vector<double> load(static_cast<size_t>(frames), 1.0);
    const double ramp = options_.load_ramp * fps;
    if (ramp <= 0) return load;
    int t = 0;
    while (t < frames) {
      if (!stance[static_cast<size_t>(t)]) {
        ++t;
        continue;
      }
      int e = t;
      while (e + 1 < frames && stance[static_cast<size_t>(e + 1)]) ++e;
      for (int k = t; k <= e; ++k) {
        const double since = t == 0 ? 1e9 : k - t + 1;
        const double until = e == frames - 1 ? 1e9 : e - k + 1;
        load[static_cast<size_t>(k)] = std::min(1.0, std::min(since, until) / ramp);
      }
      t = e + 1;
    }
    return load;
  };
  const std::vector<double> left_load = loads(left_stance_);
  const std::vector<double> right_load = loads(right_stance_);

  refs_.assign(static_cast<size_t>(frames), control::WbcReference{});
  for (int t = 0; t < frames; ++t) {
    control::WbcReference& r = refs_[static_cast<size_t>(t)];
    r.pelvis_pos = reference.root_pos.row(t).transpose();
    r.pelvis_quat = reference.RootQuat(t);
    const double as = options_.acceleration_scale;
    r.pelvis_acc = as * root_acc.row(t).transpose();
    r.pelvis_angvel = root_w.row(t).transpose();
    r.pelvis_angacc = as * root_alpha.row(t).transpose();
    r.q = reference.joint_pos.row(t).transpose();
    r.dq = dq.row(t).transpose();
    r.ddq = as * ddq.row(t).transpose();
    r.com = com.row(t).transpose();
    r.com_vel = com_vel.row(t).transpose();
    r.com_acc = as * com_acc.row(t).transpose();
    r.left_foot = feet[static_cast<size_t>(t)][0];
    r.right_foot = feet[static_cast<size_t>(t)][1];
    r.torso_quat =
        Eigen::Quaterniond(torso_quat(t, 0), torso_quat(t, 1), torso_quat(t, 2), torso_quat(t, 3));
    r.torso_angvel = torso_w.row(t).transpose();
    r.left_foot_quat = feet_q[static_cast<size_t>(t)][0];
    r.right_foot_quat = feet_q[static_cast<size_t>(t)][1];
    r.left_foot_vel = feet_vel.block<1, 3>(t, 0).transpose();
    r.right_foot_vel = feet_vel.block<1, 3>(t, 3).transpose();
    r.left_foot_angvel = feet_w.block<1, 3>(t, 0).transpose();
    r.right_foot_angvel = feet_w.block<1, 3>(t, 3).transpose();
    r.left_load = left_load[static_cast<size_t>(t)];
    r.right_load = right_load[static_cast<size_t>(t)];
    r.left_stance = left_stance_[static_cast<size_t>(t)];
    r.right_stance = right_stance_[static_cast<size_t>(t)];
  }
  log_.clear();
}

sim::PdCommand WbcTracker::Act(const sim::Scene& scene, int frame) {
  if (controller_ == nullptr || refs_.empty()) Fail("wbc tracker: Act before Reset");
  const int t = std::clamp(frame, 0, static_cast<int>(refs_.size()) - 1);
  control::WbcReference ref = refs_[static_cast<size_t>(t)];
  const auto k = static_cast<size_t>(t);
  // The physics contacts of this step, queried once while the reference holds the box.
  const bool holding = hands_on_box_[k] && scene.has_box();
  const sim::ContactSummary contacts = holding ? sim::QueryContacts(scene) : sim::ContactSummary{};
  if (holding) {
    // Hands to their places on the box (where it actually is, or where the reference has it),
    // pressed into it.
    const mjData* d = scene.data();
    const int box = scene.ids().box_body;
    // `reference`: the reference pose only while the reference carries the box and the box is
    // off the floor: a box set down early (it sagged in the hands) is not pressed on through the
    // floor. `path`: always the reference pose, so that a pushed box that lags its path is
    // pressed on towards it.
    const bool on_reference =
        options_.hand_anchor == "path" ||
        (options_.hand_anchor == "reference" && box_airborne_[k] && contacts.box_floor == 0);
    const Eigen::Vector3d centre =
        on_reference
            ? Eigen::Vector3d(box_pos_.row(t).transpose())
            : Eigen::Vector3d(d->xpos[3 * box], d->xpos[3 * box + 1], d->xpos[3 * box + 2]);
    const Eigen::Quaterniond bq = on_reference ? box_quat_[k] : scene.BodyQuat(box);
    for (int h = 0; h < 2; ++h) {
      const Eigen::Vector3d local = hands_in_box_[k][static_cast<size_t>(h)];
      Eigen::Vector3d in = -local;
      in.z() = 0;
      const Eigen::Vector3d pressed =
          local + (in.norm() > 1e-6 ? Eigen::Vector3d(options_.grip_depth * in.normalized())
                                    : Eigen::Vector3d::Zero());
      const Eigen::Vector3d target = centre + bq * pressed;
      if (h == 0) {
        ref.has_left_hand_target = true;
        ref.left_hand_target = target;
      } else {
        ref.has_right_hand_target = true;
        ref.right_hand_target = target;
      }
    }
  }
  if (options_.hand_loads && options_.hand_forces == "measured" && scene.has_box()) {
    // The forces the box exerts on each hand (contact forces of the last physics step).
    const mjModel* m = scene.model();
    const mjData* d = scene.data();
    const int box = scene.ids().box_geom;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (con.geom1 != box && con.geom2 != box) continue;
      const int other = con.geom1 == box ? con.geom2 : con.geom1;
      const int body = m->geom_bodyid[other];
      const bool left = body == scene.ids().bodies.left_hand;
      const bool right = body == scene.ids().bodies.right_hand;
      if (!left && !right) continue;
      mjtNum local[6];
      mj_contactForce(m, d, c, local);
      // local: the force of geom1 on geom2 in the contact frame (rows: normal, tangents).
      Eigen::Vector3d f = Eigen::Vector3d::Zero();
      for (int r = 0; r < 3; ++r) {
        for (int i = 0; i < 3; ++i) f[i] += con.frame[3 * r + i] * local[r];
      }
      if (con.geom2 == box) f = -f;  // the box (geom2) pushes back on the hand (geom1)
      (left ? ref.left_hand_force : ref.right_hand_force) += f;
    }
  }
  if (options_.hand_loads && options_.hand_forces == "model" && holding) {
    const sim::ContactSummary& c = contacts;
    if (c.both_hands_box()) {
      const mjData* d = scene.data();
      const int box = scene.ids().box_body;
      const Eigen::Vector3d centre(d->xpos[3 * box], d->xpos[3 * box + 1], d->xpos[3 * box + 2]);
      // The box's weight and inertia, shared by the hands, while it is off the floor.
      Eigen::Vector3d load = Eigen::Vector3d::Zero();
      if (c.box_floor == 0 && box_acc_.rows() > t) {
        load = -box_mass_ * (box_acc_.row(t).transpose() + Eigen::Vector3d(0, 0, 9.81)) / 2.0;
      }
      for (int side = 0; side < 2; ++side) {
        const int g = side == 0 ? scene.ids().left_hand_geom : scene.ids().right_hand_geom;
        const Eigen::Vector3d hand(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1],
                                   d->geom_xpos[3 * g + 2]);
        Eigen::Vector3d in = centre - hand;
        in.z() = 0;
        // The box pushes back on a hand that presses into it.
        const Eigen::Vector3d grip = in.norm() > 1e-6
                                         ? Eigen::Vector3d(-options_.grip_force * in.normalized())
                                         : Eigen::Vector3d::Zero();
        (side == 0 ? ref.left_hand_force : ref.right_hand_force) = load + grip;
      }
    }
  }
  const control::WbcOutput out = controller_->Compute(scene.data(), ref);
  const bool hand_load = ref.left_hand_force.squaredNorm() > 0;
  WbcStepLog entry;
  entry.frame = frame;
  entry.contact_points = out.contact_points;
  entry.residual_force = out.contacts.ResidualForce();
  entry.residual_moment = out.contacts.ResidualMoment();
  entry.ff_saturation = out.ff_saturation;
  entry.ff_saturation_joint = out.ff_saturation_joint;
  const Eigen::Vector3d ref_com(ref.com.x() + out.anchor_offset.x(),
                                ref.com.y() + out.anchor_offset.y(), ref.com.z());
  entry.com_error = (out.com - ref_com).norm();
  {
    const mjData* d = scene.data();
    const int pelvis = scene.ids().bodies.pelvis;
    const double yaw = std::atan2(d->xmat[9 * pelvis + 3], d->xmat[9 * pelvis]);
    const Eigen::Rotation2Dd heading(-yaw);
    entry.com_error_heading = heading * (out.com - ref_com).head<2>();
    const double omega = std::sqrt(9.81 / std::max(0.2, out.com.z()));
    entry.cp_error_heading =
        heading * ((out.com - ref_com).head<2>() + (out.com_vel - ref.com_vel).head<2>() / omega);
  }
  entry.zmp_clamped = out.zmp_clamped;
  entry.left_contact = out.left_contact;
  entry.right_contact = out.right_contact;
  entry.hand_load = hand_load;
  {
    const std::array<Eigen::Vector3d, 2> hands = controller_->HandPositions();
    if (ref.has_left_hand_target) entry.hand_error = (hands[0] - ref.left_hand_target).norm();
    if (ref.has_right_hand_target) {
      entry.hand_error = std::max(entry.hand_error, (hands[1] - ref.right_hand_target).norm());
    }
  }
  log_.push_back(entry);
  return out.command;
}

}  // namespace dart::tracking

namespace dart::tracking {

nlohmann::json WbcTracker::Diagnostics() const {
  nlohmann::json j;
  if (log_.empty()) return nlohmann::json::object();
  double sum_f = 0, max_f = 0, sum_m = 0, max_m = 0, max_com = 0, max_sat = 0, max_hand = 0;
  int no_contact = 0, loaded = 0, sat_joint = -1, saturated_steps = 0;
  std::vector<double> com_err, res_f, res_m, com_fwd, com_left, cp_fwd, cp_left, hand_err;
  std::vector<double> sat;
  std::vector<int> sat_j;
  std::vector<int> feet, stance, clamped;
  for (const WbcStepLog& e : log_) {
    sum_f += e.residual_force;
    sum_m += e.residual_moment;
    max_f = std::max(max_f, e.residual_force);
    max_m = std::max(max_m, e.residual_moment);
    max_com = std::max(max_com, e.com_error);
    if (e.ff_saturation > max_sat) {
      max_sat = e.ff_saturation;
      sat_joint = e.ff_saturation_joint;
    }
    saturated_steps += e.ff_saturation > 1.0 ? 1 : 0;
    no_contact += e.contact_points == 0 ? 1 : 0;
    loaded += e.hand_load ? 1 : 0;
    com_err.push_back(e.com_error);
    hand_err.push_back(e.hand_error);
    sat.push_back(e.ff_saturation);
    sat_j.push_back(e.ff_saturation_joint);
    max_hand = std::max(max_hand, e.hand_error);
    com_fwd.push_back(e.com_error_heading.x());
    com_left.push_back(e.com_error_heading.y());
    cp_fwd.push_back(e.cp_error_heading.x());
    cp_left.push_back(e.cp_error_heading.y());
    clamped.push_back(e.zmp_clamped ? 1 : 0);
    res_f.push_back(e.residual_force);
    res_m.push_back(e.residual_moment);
    feet.push_back((e.left_contact ? 1 : 0) + (e.right_contact ? 2 : 0));
    const auto k =
        static_cast<size_t>(std::clamp(e.frame, 0, static_cast<int>(left_stance_.size()) - 1));
    stance.push_back((left_stance_[k] ? 1 : 0) + (right_stance_[k] ? 2 : 0));
  }
  const double n = static_cast<double>(log_.size());
  j["steps"] = log_.size();
  if (!filter_report_.is_null()) j["filter"] = filter_report_;
  j["mean_residual_force_n"] = sum_f / n;
  j["max_residual_force_n"] = max_f;
  j["mean_residual_moment_nm"] = sum_m / n;
  j["max_residual_moment_nm"] = max_m;
  j["max_com_error_m"] = max_com;
  j["max_hand_error_m"] = max_hand;  // a holding hand from its target on the box
  j["max_feed_forward_saturation"] = max_sat;
  j["max_feed_forward_saturation_joint"] =
      sat_joint >= 0 ? std::string(robot::kJointNames[static_cast<size_t>(sat_joint)]) : "";
  j["steps_beyond_effort"] = saturated_steps;  // some joint's feed-forward above its limit
  j["steps_without_contact"] = no_contact;
  j["steps_with_hand_load"] = loaded;
  j["per_step"] = {{"com_error_m", com_err},
                   {"residual_force_n", res_f},
                   {"residual_moment_nm", res_m},
                   {"contact_feet", feet},
                   {"reference_stance", stance},
                   {"com_error_forward_m", com_fwd},
                   {"com_error_left_m", com_left},
                   {"capture_point_error_forward_m", cp_fwd},
                   {"capture_point_error_left_m", cp_left},
                   {"zmp_clamped", clamped},
                   {"hand_error_m", hand_err},
                   {"feed_forward_saturation", sat},
                   {"feed_forward_saturation_joint", sat_j}};
  return j;
}

}  // namespace dart::tracking
