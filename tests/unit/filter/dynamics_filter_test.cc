// The dynamics filter on hand-made clips (a sliding, tilted stance; a CoM ahead of the toes; a
// clip in the air), its options, and the two shared references (../shared/data/demos).
#include "dart/filter/dynamics_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <iostream>

#include "dart/core/config.h"
#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/kinematics/clip_ik.h"
#include "dart/kinematics/whole_body_ik.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/resample.h"
#include "dart/tasks/contact_pairs.h"
#include "dart/test_support/shared_data.h"

namespace dart::filter {
namespace {

const std::string kDemo = test_support::DemoNpz().string();
const std::string kWalk = test_support::LafanWalkCsv().string();

const robot::RobotModel& Robot() {
  static const robot::RobotModel robot = robot::RobotModel::Load();
  return robot;
}

motion::Clip ConstantClip(const Eigen::VectorXd& q, int frames) {
  motion::Clip clip;
  clip.fps = 50;
  clip.root_pos.resize(frames, 3);
  clip.root_quat.resize(frames, 4);
  clip.joint_pos.resize(frames, robot::kNumJoints);
  for (int t = 0; t < frames; ++t) kinematics::SetClipFrame(Robot(), q, clip, t);
  return clip;
}

// The sole site's pose at frame t of a clip.
struct Sole {
  Eigen::Vector3d pos;
  Eigen::Matrix3d rot;
};
Sole SoleAt(const motion::Clip& clip, int t, const std::string& site) {
  const kinematics::WholeBodyIk ik(Robot());
  const Eigen::VectorXd q = kinematics::ClipFrameQpos(Robot(), clip, t);
  return {ik.SitePosition(q, site), ik.SiteOrientation(q, site).toRotationMatrix()};
}

TEST(DynamicsFilter, SlidingTiltedStanceBecomesFlatAndFixed) {
  const int frames = 40;
  motion::Clip clip = ConstantClip(Robot().DefaultQpos(), frames);
  // The whole robot drifts forward at 4 cm/s, rolled by 0.04 rad and 1 cm into the floor: both
  // soles slide, tilt and penetrate.
  for (int t = 0; t < frames; ++t) {
    clip.root_pos(t, 0) += 0.0008 * t;
    clip.root_pos(t, 2) -= 0.01;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitX()));
    motion::QuatToWxyz(q, clip.root_quat.row(t).data());
  }
  const Sole before0 = SoleAt(clip, 0, "left_foot"),
             before1 = SoleAt(clip, frames - 1, "left_foot");
  ASSERT_GT((before1.pos - before0.pos).norm(), 0.02);
  ASSERT_GT(std::acos(before0.rot(2, 2)), 0.03);

  FilterOptions options;
  options.correct_zmp = false;  // only the feet
  const FilterResult r = FilterReference(clip, Robot(), options);
  EXPECT_EQ(r.report.left_stance_segments, 1);
  EXPECT_EQ(r.report.right_stance_segments, 1);
  EXPECT_EQ(r.report.ik_failed_frames, 0) << r.report.ik_failures;
  for (const char* site : {"left_foot", "right_foot"}) {
    const Sole first = SoleAt(r.clip, 0, site);
    for (int t = 0; t < frames; ++t) {
      const Sole s = SoleAt(r.clip, t, site);
      EXPECT_NEAR(s.pos.z(), 0.0, 1.5e-3) << site << " frame " << t;
      EXPECT_LT(std::acos(std::min(1.0, s.rot(2, 2))), 0.012) << site << " frame " << t;
      EXPECT_LT((s.pos - first.pos).head<2>().norm(), 2e-3) << site << " frame " << t;
    }
  }
  EXPECT_GT(r.report.before.max_penetration, 0.005);
  EXPECT_LT(r.report.after.max_penetration, 2e-3);
  EXPECT_LT(r.report.after.max_sliding, 1e-3);
  // The schedule is written for the tracker.
  ASSERT_EQ(r.clip.contact_names, FilterContactNames());
  EXPECT_EQ(r.clip.contacts.col(0).sum(), frames);
  EXPECT_EQ(r.clip.contacts.col(2).sum(), 0);
  EXPECT_EQ(r.clip.metadata.at("filtered"), "1");
}

TEST(DynamicsFilter, ComAheadOfTheToesIsPulledBackOverTheFeet) {
  // A static pose, feet flat, CoM 12 cm ahead of the standing CoM: the ZMP (= CoM) is in front
  // of the soles in every frame.
  const kinematics::WholeBodyIk ik(Robot());
  const Eigen::VectorXd q0 = Robot().DefaultQpos();
  kinematics::IkProblem p;
  for (const char* site : {"left_foot", "right_foot"}) {
    for (const kinematics::Target& t : ik.HoldSitePose(q0, site, 100.0)) p.targets.push_back(t);
  }
  const Eigen::Vector3d com = ik.Com(q0);
  p.targets.push_back(kinematics::Target::ComXY(com.head<2>() + Eigen::Vector2d(0.12, 0.0)));
  const kinematics::IkResult lean = ik.Solve(p, q0);
  ASSERT_LT((ik.Com(lean.qpos) - com).head<2>().norm() - 0.12, 0.01);
  const motion::Clip clip = ConstantClip(lean.qpos, 50);

  const FilterResult r = FilterReference(clip, Robot(), FilterOptions{});
  std::cerr << r.report.ToJson().dump(1) << "\n";
  EXPECT_EQ(r.report.before.zmp_outside_frames, 50);
  EXPECT_LE(r.report.after.zmp_outside_frames, 2);
  EXPECT_GT(r.report.max_com_shift, 0.035);  // measured 0.047 m
  EXPECT_LT(r.report.after.max_sliding, 1e-3);
}

TEST(DynamicsFilter, FlightFramesAreUntouched) {
  Eigen::VectorXd q = Robot().DefaultQpos();
  q[Robot().BaseQposAdr() + 2] += 0.5;  // half a metre in the air
  const motion::Clip clip = ConstantClip(q, 20);
  const FilterResult r = FilterReference(clip, Robot(), FilterOptions{});
  EXPECT_EQ(r.report.left_stance_segments + r.report.right_stance_segments, 0);
  EXPECT_EQ(r.report.after.flight_frames, 20);
  EXPECT_LT((r.clip.joint_pos - clip.joint_pos).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((r.clip.root_pos - clip.root_pos).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(r.clip.contacts.sum(), 0);
}

// How deep hand h's collision box is in a box: the largest depth of its 8 corners below the
// box surface (m, > 0 inside), or minus the smallest corner distance when no corner is inside.
double HandDepth(const motion::Clip& clip, int t, const std::string& hand,
                 const Eigen::Vector3d& size) {
  const kinematics::WholeBodyIk ik(Robot());
  const tasks::ContactBody& b = tasks::FindContactBody(hand);
  const Eigen::VectorXd q = kinematics::ClipFrameQpos(Robot(), clip, t);
  const Eigen::Vector3d origin = ik.BodyPosition(q, b.body);
  const Eigen::Quaterniond rot = ik.BodyOrientation(q, b.body);
  const double* half = Robot().model()->geom_size + 3 * Robot().GeomId(b.geom);
  double depth = -1e9;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner(b.probe[0] + ((c & 1) ? half[0] : -half[0]),
                                 b.probe[1] + ((c & 2) ? half[1] : -half[1]),
                                 b.probe[2] + ((c & 4) ? half[2] : -half[2]));
    const Eigen::Vector3d p = origin + rot * corner;
    const Eigen::Vector3d local = clip.ObjectQuat(t).inverse() * (p - clip.ObjectPos(t));
    const double inside = (0.5 * size - local.cwiseAbs()).minCoeff();
    depth = std::max(depth, inside > 0 ? inside
                                       : -tasks::PointBoxDistance(p, clip.ObjectPos(t),
                                                                  clip.ObjectQuat(t), size));
  }
  return depth;
}

TEST(DynamicsFilterOnData, DemoZmpInsideFeetFixedHandsOnTheBox) {
  const motion::Clip clip = motion::ImportClip(kDemo, motion::ImportOptions{}, Robot().model());
  ASSERT_EQ(clip.frames(), 325);
  const tasks::BoxSpec box;  // the physics box, 0.32 x 0.30 x 0.30
  const FilterResult r = FilterReference(clip, Robot(), FilterOptions{}, box);
  const FilterReport& rep = r.report;
  std::cerr << rep.ToJson().dump(1) << "\n";
  // Measured (docs/filter.md, 2026-12-17): ZMP outside 156 -> 30 frames, total sliding 0.27 ->
  // 0.014 m, penetration 5.8 mm -> 5e-8 m, no IK failure, mean residual force 2.48 -> 0.42 N;
  // bounds about 30 % above (the filter is deterministic for one build).
  EXPECT_EQ(rep.before.zmp_outside_frames, 156);
  EXPECT_LE(rep.after.zmp_outside_frames, 40);
  EXPECT_LT(rep.after.total_sliding, 0.018);
  EXPECT_LT(rep.after.max_penetration, 1e-5);
  EXPECT_EQ(rep.ik_failed_frames, 0) << rep.ik_failures;
  EXPECT_LT(rep.after.mean_residual_force, 0.55);
  // Holding hands are on the physics box's faces (the reference's are ~8 cm off them); measured
  // 254 and 275 hold frames.
  ASSERT_GT(rep.left_hold_frames, 230);
  ASSERT_GT(rep.right_hold_frames, 250);
  // The reference's hands sink into the smaller box or float off it; the filtered ones press
  // `squeeze` into its faces, within the IK's hold tolerance.
  const FilterOptions defaults;
  const double squeeze = defaults.hands.squeeze, tolerance = defaults.ik.hold_tolerance + 0.002;
  std::array<int, 2> near_before{}, near_after{}, exact_after{}, holds{};
  for (int t = 0; t < clip.frames(); ++t) {
    for (size_t h = 0; h < 2; ++h) {
      if (r.clip.contacts(t, 2 + static_cast<int>(h)) < 0.5) continue;
      const char* hand = h == 0 ? "left_hand" : "right_hand";
      const double before = HandDepth(clip, t, hand, box.size) - squeeze;
      const double after = HandDepth(r.clip, t, hand, box.size) - squeeze;
      near_before[h] += std::abs(before) < tolerance;
      near_after[h] += std::abs(after) < tolerance;
      exact_after[h] += std::abs(after) < 0.002;
      ++holds[h];
    }
  }
  for (size_t h = 0; h < 2; ++h) {
    std::cerr << (h == 0 ? "left" : "right") << " hand, hold frames within " << tolerance
              << " m of the squeeze depth: " << near_before[h] << " -> " << near_after[h]
              << " (within 2 mm: " << exact_after[h] << ") of " << holds[h] << "\n";
    // Measured: both hands press 1 cm (+- 2 mm) in every hold frame (254 of 254, 275 of 275).
    EXPECT_GE(exact_after[h], 0.98 * holds[h]);
    EXPECT_GT(exact_after[h], near_before[h]);
  }
  // The box path is the reference's.
  EXPECT_EQ((r.clip.object_pos - clip.object_pos).cwiseAbs().maxCoeff(), 0.0);
}

TEST(DynamicsFilterOnData, WalkZmpInsideNoSliding) {
  motion::ImportOptions io;
  io.start_s = 0;
  io.end_s = 10;
  const motion::Clip clip = motion::ImportClip(kWalk, io, Robot().model());
  ASSERT_EQ(clip.frames(), 500);
  const FilterResult r = FilterReference(clip, Robot(), FilterOptions{});
  const FilterReport& rep = r.report;
  std::cerr << rep.ToJson().dump(1) << "\n";
  // Measured (docs/filter.md): ZMP outside 144 -> 2 frames, total sliding 0.27 -> 0.052 m (the
  // heel-strike and toe-off frames, tilted beyond stance.max_tilt, are swing for the filter and
  // their lowest corner moves as the reference's does), penetration 7 mm -> 7e-8 m.
  EXPECT_EQ(rep.before.zmp_outside_frames, 144);
  EXPECT_LE(rep.after.zmp_outside_frames, 3);
  EXPECT_LT(rep.after.total_sliding, 0.068);
  EXPECT_LT(rep.after.max_penetration, 1e-5);
  EXPECT_EQ(rep.ik_failed_frames, 0) << rep.ik_failures;
  EXPECT_EQ(rep.left_hold_frames + rep.right_hold_frames, 0);
}

// The largest second difference of the joint angles (rad/s^2 at the clip's fps).
double MaxJointAcceleration(const motion::Clip& clip) {
  const double fps2 = clip.fps * clip.fps;
  double out = 0.0;
  for (int t = 1; t + 1 < clip.frames(); ++t) {
    const Eigen::ArrayXd a =
        (clip.joint_pos.row(t + 1) - 2.0 * clip.joint_pos.row(t) + clip.joint_pos.row(t - 1))
            .transpose()
            .array()
            .abs() *
        fps2;
    out = std::max(out, a.maxCoeff());
  }
  return out;
}

TEST(DynamicsFilterOnData, WalkTenToTwentyIsSmoothAndDynamicallyClean) {
  // Walk 10-20 s: before the continuity terms, the ankle-limited flattening and the smoothing
  // the filter left 51 IK failures, joint accelerations of 16,000 rad/s^2 and required forces
  // of 29,000 N there.
  motion::ImportOptions io;
  io.start_s = 10;
  io.end_s = 20;
  const motion::Clip clip = motion::ImportClip(kWalk, io, Robot().model());
  ASSERT_EQ(clip.frames(), 500);
  const FilterResult r = FilterReference(clip, Robot(), FilterOptions{});
  const FilterReport& rep = r.report;
  EXPECT_EQ(rep.ik_failed_frames, 0) << rep.ik_failures;
  const double acc_in = MaxJointAcceleration(clip), acc_out = MaxJointAcceleration(r.clip);
  std::cerr << "max joint acceleration " << acc_in << " -> " << acc_out << " rad/s^2\n";
  // Measured (docs/filter.md): 294 -> 418 rad/s^2; max required force 419 -> 505 N (robot
  // weight 327 N), torque excess 0, mean residual 6.28 -> 0.39 N, ZMP outside 306 -> 42 frames;
  // bounds about 30 % above.
  EXPECT_LT(acc_out, 545.0);
  EXPECT_DOUBLE_EQ(rep.max_joint_acceleration_before, acc_in);
  EXPECT_DOUBLE_EQ(rep.max_joint_acceleration_after, acc_out);
  EXPECT_LT(rep.after.max_required_force, 660.0);
  EXPECT_LT(rep.after.max_torque_excess, 1.0) << rep.after.max_torque_excess_joint;
  EXPECT_LT(rep.after.mean_residual_force, 0.51);
  EXPECT_LE(rep.after.zmp_outside_frames, 55);
  EXPECT_LT(rep.after.max_penetration, 1e-5);
}

TEST(FilterOptions, DefaultConfigMatchesTheDefaults) {
  const FilterOptions o =
      FilterOptions::FromConfig(Config::Load(ConfigPath("filter/default.yaml").string()));
  const FilterOptions d;
  EXPECT_EQ(o.stance.min_stance_frames, d.stance.min_stance_frames);
  EXPECT_DOUBLE_EQ(o.stance.exit_height, d.stance.exit_height);
  EXPECT_DOUBLE_EQ(o.zmp.support_margin, d.zmp.support_margin);
  EXPECT_DOUBLE_EQ(o.preview.r, d.preview.r);
  EXPECT_EQ(o.preview.iterations, d.preview.iterations);
  EXPECT_DOUBLE_EQ(o.ik.foot_weight, d.ik.foot_weight);
  EXPECT_DOUBLE_EQ(o.hands.squeeze, d.hands.squeeze);
  EXPECT_DOUBLE_EQ(o.scoring.max_zmp_outside, d.scoring.max_zmp_outside);
  EXPECT_DOUBLE_EQ(o.stance.max_tilt, d.stance.max_tilt);
  EXPECT_EQ(o.stance.ankle_limited, d.stance.ankle_limited);
  EXPECT_DOUBLE_EQ(o.stance.ankle_margin, d.stance.ankle_margin);
  EXPECT_DOUBLE_EQ(o.zmp.max_correction, d.zmp.max_correction);
  EXPECT_DOUBLE_EQ(o.preview.max_com_shift, d.preview.max_com_shift);
  EXPECT_DOUBLE_EQ(o.ik.posture_memory, d.ik.posture_memory);
  EXPECT_EQ(o.smoothing.window, d.smoothing.window);
  EXPECT_EQ(o.smoothing.repeat, d.smoothing.repeat);
  EXPECT_DOUBLE_EQ(o.smoothing.posture_weight, d.smoothing.posture_weight);
}

TEST(FilterOptions, ReadsValuesAndRejectsBadKeys) {
  const FilterOptions o = FilterOptions::FromConfig(Config::Parse(
      "correct_zmp: false\nstance:\n  anchor: first\n  min_stance_frames: 7\nhands:\n  squeeze: "
      "0.02\n",
      "test"));
  EXPECT_FALSE(o.correct_zmp);
  EXPECT_FALSE(o.stance.anchor_mean);
  EXPECT_EQ(o.stance.min_stance_frames, 7);
  EXPECT_DOUBLE_EQ(o.hands.squeeze, 0.02);
  const FilterOptions n = FilterOptions::FromConfig(
      Config::Parse("stance:\n  max_tilt: 0.4\n  ankle_limited: false\nik:\n  posture_memory: 0\n"
                    "smoothing:\n  window: 1\npreview:\n  max_com_shift: 0.05\n",
                    "test"));
  EXPECT_DOUBLE_EQ(n.stance.max_tilt, 0.4);
  EXPECT_FALSE(n.stance.ankle_limited);
  EXPECT_DOUBLE_EQ(n.ik.posture_memory, 0.0);
  EXPECT_EQ(n.smoothing.window, 1);
  EXPECT_DOUBLE_EQ(n.preview.max_com_shift, 0.05);
  EXPECT_THROW(FilterOptions::FromConfig(Config::Parse("smoothing:\n  window: 0\n", "test")),
               Error);
  try {
    FilterOptions::FromConfig(Config::Parse("stance:\n  enter_heigth: 0.1\n", "test"));
    FAIL() << "no error for an unknown key";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("enter_heigth"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FilterOptions::FromConfig(Config::Parse("zmp:\n  support_margin: -1\n", "test")),
               Error);
  EXPECT_THROW(FilterOptions::FromConfig(
                   Config::Parse("stance:\n  enter_height: 0.06\n  exit_height: 0.04\n", "test")),
               Error);
}

}  // namespace
}  // namespace dart::filter
