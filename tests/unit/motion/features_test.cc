#include "dart/motion/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "dart/motion/clip_io.h"
#include "dart/motion/g1_joints.h"
#include "dart/motion/resample.h"
#include "dart/robot/robot_model.h"
#include "test_util.h"

namespace dart::motion {
namespace {

using testing::ExpectError;
constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-5;

Eigen::Quaterniond AxisAngle(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

Eigen::VectorXd SomeDefaultPose() {
  Eigen::VectorXd q(kG1NumJoints);
  for (int j = 0; j < kG1NumJoints; ++j) q(j) = 0.01 * (j - 14);
  return q;
}

// A synthetic clip with a box: root yaw psi(t), tilt pitch(t) about the body y axis and a bit
// of roll, walking on a curve; joints move; the box is carried in front of the pelvis and spins.
Clip Synthetic(int frames, double yaw0, double yaw_rate, double max_pitch, bool object = true) {
  Clip c;
  c.fps = 50;
  c.root_pos.resize(frames, 3);
  c.root_quat.resize(frames, 4);
  c.joint_pos.resize(frames, kG1NumJoints);
  if (object) {
    c.object_pos.resize(frames, 3);
    c.object_quat.resize(frames, 4);
  }
  for (int f = 0; f < frames; ++f) {
    const double t = f / c.fps;
    const double s = std::sin(kPi * f / (frames - 1));  // 0 -> 1 -> 0
    const double yaw = yaw0 + yaw_rate * t;
    const Eigen::Quaterniond q = AxisAngle(yaw, Eigen::Vector3d::UnitZ()) *
                                 AxisAngle(max_pitch * s, Eigen::Vector3d::UnitY()) *
                                 AxisAngle(0.2 * std::sin(3 * t), Eigen::Vector3d::UnitX());
    c.root_pos.row(f) << 2.0 + std::cos(yaw), -1.0 + std::sin(yaw), 0.78 - 0.3 * s;
    QuatToWxyz(q, c.root_quat.row(f).data());
    for (int j = 0; j < kG1NumJoints; ++j) c.joint_pos(f, j) = 0.3 * std::sin(t + 0.1 * j);
    if (object) {
      const Eigen::Vector3d o =
          c.RootPos(f) + q * Eigen::Vector3d(0.4, 0.05 * std::sin(t), -0.1 - 0.1 * s);
      c.object_pos.row(f) = o.transpose();
      QuatToWxyz(q * AxisAngle(2.0 * t, Eigen::Vector3d(1, 1, 0)), c.object_quat.row(f).data());
    }
  }
  return c;
}

double MaxTiltDeg(const Clip& c) {
  double worst = 0;
  for (int f = 0; f < c.frames(); ++f) {
    const Eigen::Vector3d z = c.RootQuat(f) * Eigen::Vector3d::UnitZ();
    worst = std::max(worst, std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180 / kPi);
  }
  return worst;
}

// Max errors between two clips over the frames of `b` (b's frame i is a's frame i + offset).
struct ClipError {
  double pos = 0, rot = 0, joints = 0, obj_pos = 0, obj_rot = 0;
};
ClipError Compare(const Clip& a, const Clip& b, int offset = 0) {
  ClipError e;
  for (int i = 0; i < b.frames(); ++i) {
    const int f = i + offset;
    e.pos = std::max(e.pos, (a.RootPos(f) - b.RootPos(i)).cwiseAbs().maxCoeff());
    e.rot = std::max(e.rot, a.RootQuat(f).angularDistance(b.RootQuat(i)));
    e.joints = std::max(e.joints, (a.joint_pos.row(f) - b.joint_pos.row(i)).cwiseAbs().maxCoeff());
    if (a.has_object() && b.has_object()) {
      e.obj_pos = std::max(e.obj_pos, (a.ObjectPos(f) - b.ObjectPos(i)).cwiseAbs().maxCoeff());
      e.obj_rot = std::max(e.obj_rot, a.ObjectQuat(f).angularDistance(b.ObjectQuat(i)));
    }
  }
  return e;
}

void ExpectClose(const ClipError& e, double tol, const std::string& what) {
  EXPECT_LT(e.pos, tol) << what;
  EXPECT_LT(e.rot, tol) << what;
  EXPECT_LT(e.joints, tol) << what;
  EXPECT_LT(e.obj_pos, tol) << what;
  EXPECT_LT(e.obj_rot, tol) << what;
}

// clip -> windows -> clip (stitched, chained anchors and stored anchors) and
// features -> clip -> features for every window.
void RoundTrip(const Clip& clip, const FrameFeatures& codec, const WindowSpec& spec,
               const std::string& what) {
  const std::vector<Window> windows = SegmentClip(clip, codec, spec);
  ASSERT_FALSE(windows.empty()) << what;
  double worst_feature = 0;  // features -> clip -> features
  for (const auto& w : windows) {
    ASSERT_EQ(w.features.rows(), spec.rows());
    ASSERT_EQ(w.features.cols(), codec.layout().dim());
    // t0's own features: no displacement, no yaw change.
    const int a = spec.AnchorRow();
    EXPECT_NEAR(w.features(a, 0), 0.0, 1e-12);
    EXPECT_NEAR(w.features(a, 1), 0.0, 1e-12);
    EXPECT_NEAR(w.features(a, codec.layout().Get(FeatureGroup::kRootYaw).offset), 0.0, 1e-12);
    // features -> clip -> features.
    const Clip decoded = DecodeWindow(w, codec);
    const AnchorPose again = AnchorAt(decoded, a);
    EXPECT_NEAR((again.pos - w.anchor.pos).norm(), 0.0, 1e-9);
    EXPECT_NEAR(WrapAngle(again.yaw - w.anchor.yaw), 0.0, 1e-9);
    std::vector<int> rows(static_cast<size_t>(spec.rows()));
    for (int r = 0; r < spec.rows(); ++r) rows[static_cast<size_t>(r)] = r;
    const RowMatrix re = codec.Encode(decoded, rows, again, a);
    worst_feature = std::max(worst_feature, (re - w.features).cwiseAbs().maxCoeff());
    EXPECT_LT((re - w.features).cwiseAbs().maxCoeff(), kTol)
        << what << " window " << w.anchor_frame;
    // Decoded rows against the source frames.
    Clip src;
    src.fps = clip.fps;
    auto pick = [&](const RowMatrix& m) {
      RowMatrix out(spec.rows(), m.cols());
      for (int r = 0; r < spec.rows(); ++r) out.row(r) = m.row(w.frames[static_cast<size_t>(r)]);
      return out;
    };
    src.root_pos = pick(clip.root_pos);
    src.root_quat = pick(clip.root_quat);
    src.joint_pos = pick(clip.joint_pos);
    if (w.has_object) {
      src.object_pos = pick(clip.object_pos);
      src.object_quat = pick(clip.object_quat);
    }
    ExpectClose(Compare(src, decoded), kTol, what + " decode");
  }
  for (bool chain : {true, false}) {
    const Clip stitched = StitchWindows(windows, codec, spec, {.chain_anchors = chain});
    const int offset = std::stoi(stitched.metadata.at("frame_offset"));
    EXPECT_EQ(offset, 0);
    EXPECT_GE(stitched.frames(), std::min(clip.frames(), spec.rows()));
    EXPECT_EQ(stitched.has_object(), clip.has_object() && codec.layout().with_object());
    // Padded windows run past the clip's end; their rows there repeat the last frame.
    const int inside = std::min(stitched.frames(), clip.frames());
    if (!spec.pad) {
      EXPECT_EQ(stitched.frames(), inside);
    }
    const ClipError e = Compare(clip, SliceFrames(stitched, 0, inside), offset);
    ExpectClose(e, kTol, what + (chain ? " chained" : " own"));
    std::printf(
        "%s (%s): %zu windows, max error pos %.1e m, rot %.1e rad, joints %.1e rad, "
        "object %.1e m %.1e rad, features %.1e\n",
        what.c_str(), chain ? "chained" : "own anchors", windows.size(), e.pos, e.rot, e.joints,
        e.obj_pos, e.obj_rot, worst_feature);
    if (stitched.frames() > inside) {
      const Clip last = SliceFrames(clip, clip.frames() - 1, clip.frames());
      const Clip tail = SliceFrames(stitched, inside, stitched.frames());
      for (int i = 0; i < tail.frames(); ++i) {
        ExpectClose(Compare(last, SliceFrames(tail, i, i + 1)), kTol, what + " padded tail");
      }
    }
    // Signs are continuous.
    for (int f = 1; f < stitched.frames(); ++f) {
      EXPECT_GE(stitched.root_quat.row(f).dot(stitched.root_quat.row(f - 1)), 0.0);
    }
  }
}

// ---- Rotation helpers ------------------------------------------------------------------------

TEST(Features, WrapAngle) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.5), 0.5);
  EXPECT_NEAR(WrapAngle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, 1e-15);  // (-pi, pi]
  EXPECT_NEAR(WrapAngle(kPi), kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(7 * 2 * kPi + 0.25), 0.25, 1e-12);
}

TEST(Features, SplitYawReconstructsAndIsYawFree) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    const YawTilt yt = SplitYaw(q);
    EXPECT_GT(yt.yaw, -kPi - 1e-15);
    EXPECT_LE(yt.yaw, kPi + 1e-15);
    EXPECT_EQ(yt.tilt.z(), 0.0);
    EXPECT_GE(yt.tilt.w(), 0.0);
    EXPECT_LT((YawQuat(yt.yaw) * yt.tilt).angularDistance(q), 1e-12);
    // The tilt's own yaw is zero.
    EXPECT_NEAR(SplitYaw(yt.tilt).yaw, 0.0, 1e-12);
  }
  // Pure yaw.
  for (double yaw : {-3.1, -1.0, 0.0, 0.7, 3.1, kPi}) {
    EXPECT_NEAR(SplitYaw(YawQuat(yaw)).yaw, yaw, 1e-14);
    const Eigen::Quaterniond q = YawQuat(yaw);
    EXPECT_NEAR(SplitYaw(Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z())).yaw, yaw, 1e-14);
  }
  // Upside down: yaw undefined, 0 by convention, and no NaN.
  const YawTilt flip = SplitYaw(AxisAngle(kPi, Eigen::Vector3d(1, 1, 0)));
  EXPECT_EQ(flip.yaw, 0.0);
  EXPECT_TRUE(flip.tilt.coeffs().allFinite());
}

TEST(Features, YawHasNoSingularityAtNinetyNineDegreesForward) {
  const double pitch = 99.0 * kPi / 180;
  for (double yaw = -kPi + 0.05; yaw < kPi; yaw += 0.25) {
    const Eigen::Quaterniond q =
        AxisAngle(yaw, Eigen::Vector3d::UnitZ()) * AxisAngle(pitch, Eigen::Vector3d::UnitY());
    const YawTilt yt = SplitYaw(q);
    EXPECT_NEAR(WrapAngle(yt.yaw - yaw), 0.0, 1e-12) << yaw;
    EXPECT_LT(yt.tilt.angularDistance(AxisAngle(pitch, Eigen::Vector3d::UnitY())), 1e-12);
    // The usual heading atan2(R10, R00) is off by pi here: the pelvis x axis points backwards-down.
    const Eigen::Matrix3d r = q.toRotationMatrix();
    EXPECT_NEAR(std::abs(WrapAngle(std::atan2(r(1, 0), r(0, 0)) - yaw)), kPi, 1e-9);
  }
  // Sweeping the pitch through 90 deg at a fixed yaw keeps the yaw fixed and the 6D continuous.
  const double yaw = 2.5;
  Vector6d prev = Rot6dFromMatrix(Eigen::Matrix3d::Identity());
  for (int i = 0; i <= 130; ++i) {  // the swing-twist singularity is at 180 deg
    const double p = i * kPi / 180;
    const Eigen::Quaterniond q = AxisAngle(yaw, Eigen::Vector3d::UnitZ()) *
                                 AxisAngle(p, Eigen::Vector3d::UnitY()) *
                                 AxisAngle(0.3, Eigen::Vector3d::UnitX());
    const YawTilt yt = SplitYaw(q);
    const Vector6d six = Rot6dFromMatrix(yt.tilt.toRotationMatrix());
    if (i > 0) {
      EXPECT_LT((six - prev).norm(), 0.05) << "pitch " << i << " deg";
    }
    prev = six;
    // Pitch and roll stay in the tilt: re-applying the yaw recovers q.
    EXPECT_LT((YawQuat(yt.yaw) * yt.tilt).angularDistance(q), 1e-12);
  }
}

TEST(Features, Rot6dRoundTripAndGramSchmidt) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Matrix3d r =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Vector6d v = Rot6dFromMatrix(r);
    EXPECT_DOUBLE_EQ(v(0), r(0, 0));
    EXPECT_DOUBLE_EQ(v(1), r(1, 0));
    EXPECT_DOUBLE_EQ(v(3), r(0, 1));
    EXPECT_LT((MatrixFromRot6d(v) - r).cwiseAbs().maxCoeff(), 1e-14);
    // A scaled, skewed prediction still gives a proper rotation close to r.
    Vector6d noisy = v;
    noisy.head<3>() *= 2.0;
    noisy.tail<3>() += 0.01 * v.head<3>();
    const Eigen::Matrix3d back = MatrixFromRot6d(noisy);
    EXPECT_LT((back.transpose() * back - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(back.determinant(), 1.0, 1e-12);
    EXPECT_LT((back.col(0) - r.col(0)).norm(), 1e-12);
  }
  EXPECT_EQ(MatrixFromRot6d(Vector6d::Zero()), Eigen::Matrix3d::Identity());
  Vector6d parallel;
  parallel << 1, 0, 0, 2, 0, 0;
  EXPECT_EQ(MatrixFromRot6d(parallel), Eigen::Matrix3d::Identity());
}

// ---- Layout ----------------------------------------------------------------------------------

TEST(Features, LayoutGroupsOffsetsAndMasks) {
  const FeatureLayout full(true);
  EXPECT_EQ(full.dim(), 48);
  const std::vector<std::pair<std::string, int>> expected = {
      {"root_xy", 2},     {"root_height", 1}, {"root_yaw", 1},    {"joints", 29},
      {"root_tilt6d", 6}, {"object_pos", 3},  {"object_rot6d", 6}};
  ASSERT_EQ(full.groups().size(), expected.size());
  int offset = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(full.groups()[i].name, expected[i].first);
    EXPECT_EQ(full.groups()[i].size, expected[i].second);
    EXPECT_EQ(full.groups()[i].offset, offset);
    offset += expected[i].second;
  }
  EXPECT_EQ(full.Get("joints").offset, 4);
  EXPECT_EQ(full.Get(FeatureGroup::kObjectRot6d).offset, 42);
  EXPECT_EQ(full.Get(FeatureGroup::kJoints).stream, FeatureStream::kLocal);
  EXPECT_EQ(full.Get(FeatureGroup::kObjectPos).stream, FeatureStream::kGlobal);

  const std::vector<FeatureGroup> some = {FeatureGroup::kRootYaw, FeatureGroup::kObjectPos};
  const Eigen::VectorXd m = full.Mask(some);
  ASSERT_EQ(m.size(), 48);
  EXPECT_EQ(m.sum(), 4.0);
  EXPECT_EQ(m(3), 1.0);
  EXPECT_EQ(m.segment(39, 3), Eigen::Vector3d::Ones());
  EXPECT_EQ(m(2), 0.0);
  EXPECT_EQ(m(42), 0.0);
  EXPECT_EQ(full.Mask(std::vector<std::string>{"root_yaw", "object_pos"}), m);
  const auto b = full.MaskBool(some);
  EXPECT_EQ(b.count(), 4);
  EXPECT_TRUE(b(39));
  EXPECT_FALSE(b(0));
  EXPECT_EQ(full.Mask(std::vector<FeatureGroup>{}).sum(), 0.0);
  // The two streams partition the dimensions: global 2+1+1+3+6, local 29+6.
  const Eigen::VectorXd g = full.StreamMask(FeatureStream::kGlobal);
  const Eigen::VectorXd l = full.StreamMask(FeatureStream::kLocal);
  EXPECT_EQ(g.sum(), 13.0);
  EXPECT_EQ(l.sum(), 35.0);
  EXPECT_EQ((g + l), Eigen::VectorXd::Ones(48));

  const auto names = full.DimNames();
  ASSERT_EQ(names.size(), 48u);
  EXPECT_EQ(names[0], "root_xy.x");
  EXPECT_EQ(names[3], "root_yaw.dyaw");
  EXPECT_EQ(names[4], "joints.left_hip_pitch_joint");
  EXPECT_EQ(names[32], "joints.right_wrist_yaw_joint");
  EXPECT_EQ(names[36], "root_tilt6d.r01");
  EXPECT_EQ(names[47], "object_rot6d.r21");

  const FeatureLayout robot_only(false);
  EXPECT_EQ(robot_only.dim(), 39);
  EXPECT_EQ(robot_only.groups().size(), 5u);
  EXPECT_FALSE(robot_only.Find(FeatureGroup::kObjectPos).has_value());
  ExpectError([&] { robot_only.Get(FeatureGroup::kObjectPos); }, {"no group", "object_pos"});
  ExpectError([&] { robot_only.Mask(some); }, {"object_pos"});
  ExpectError([&] { full.Get("joint"); }, {"unknown feature group 'joint'", "joints"});
}

// ---- Encoding --------------------------------------------------------------------------------

TEST(Features, EncodesKnownValues) {
  // Anchor facing +y (yaw 90 deg) at (1, 2); a frame moved 1 m along world +x, turned to yaw
  // 180 deg, 0.7 m high; the box 0.5 m in front of the pelvis (its +x) rotated with it.
  Clip c;
  c.fps = 50;
  c.root_pos.resize(2, 3);
  c.root_quat.resize(2, 4);
  c.joint_pos = RowMatrix::Zero(2, kG1NumJoints);
  c.object_pos.resize(2, 3);
  c.object_quat.resize(2, 4);
  c.root_pos.row(0) << 1, 2, 0.8;
  c.root_pos.row(1) << 2, 2, 0.7;
  QuatToWxyz(YawQuat(kPi / 2), c.root_quat.row(0).data());
  QuatToWxyz(YawQuat(kPi), c.root_quat.row(1).data());
  c.joint_pos(1, 3) = 0.5;  // left knee
  for (int f = 0; f < 2; ++f) {
    c.object_pos.row(f) = (c.RootPos(f) + c.RootQuat(f) * Eigen::Vector3d(0.5, 0, 0)).transpose();
    c.object_quat.row(f) = c.root_quat.row(f);
  }
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(kG1NumJoints);
  dq(3) = 0.2;
  const FrameFeatures codec(FeatureLayout(true), dq);
  const std::vector<int> frames = {0, 1};
  const RowMatrix x = codec.Encode(c, frames, AnchorAt(c, 0), 0);
  EXPECT_NEAR(x(1, 0), 0.0, 1e-12);  // world +x is the anchor's right: local -y
  EXPECT_NEAR(x(1, 1), -1.0, 1e-12);
  EXPECT_NEAR(x(1, 2), 0.7, 1e-12);
  EXPECT_NEAR(x(1, 3), kPi / 2, 1e-12);
  EXPECT_NEAR(x(1, 4 + 3), 0.3, 1e-12);
  EXPECT_NEAR(x(0, 4 + 3), -0.2, 1e-12);
  // Upright: tilt 6D is the identity's first two columns.
  Vector6d id6;
  id6 << 1, 0, 0, 0, 1, 0;
  EXPECT_LT((x.row(1).segment<6>(33).transpose() - id6).norm(), 1e-12);
  // Box in the base frame: (0.5, 0, 0), same orientation.
  EXPECT_LT((x.row(1).segment<3>(39).transpose() - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);
  EXPECT_LT((x.row(1).segment<6>(42).transpose() - id6).norm(), 1e-12);
  // Deterministic: bit-identical on a second call.
  EXPECT_EQ(codec.Encode(c, frames, AnchorAt(c, 0), 0), x);
}

TEST(Features, ObjectInTheTiltedBaseFrame) {
  // The base frame of the object groups is the full pelvis frame: a box fixed relative to a
  // pelvis that pitches keeps constant object features.
  const Clip c = Synthetic(60, 0.3, 0.0, 1.2);
  const FrameFeatures codec(FeatureLayout(true), SomeDefaultPose());
  std::vector<int> frames(60);
  for (int f = 0; f < 60; ++f) frames[static_cast<size_t>(f)] = f;
  const RowMatrix x = codec.Encode(c, frames, AnchorAt(c, 0), 0);
  for (int f = 0; f < 60; ++f) {
    const double t = f / 50.0;
    const double s = std::sin(kPi * f / 59);
    EXPECT_NEAR(x(f, 39), 0.4, 1e-12);
    EXPECT_NEAR(x(f, 40), 0.05 * std::sin(t), 1e-12);
    EXPECT_NEAR(x(f, 41), -0.1 - 0.1 * s, 1e-12);
  }
}

TEST(Features, YawUnwrapsAcrossPlusMinusPi) {
  // Yaw from 2.9 rad rising 2 rad/s for 2 s: crosses +pi, where the world yaw jumps to -pi; the
  // feature must stay continuous. (Pitch and roll add a small twist, hence the loose step.)
  const Clip c = Synthetic(101, 2.9, 2.0, 0.4);
  const FrameFeatures codec(FeatureLayout(true), SomeDefaultPose());
  const WindowSpec spec{.history = 5, .horizon = 96, .stride = 10};
  const auto windows = SegmentClip(c, codec, spec);
  ASSERT_EQ(windows.size(), 1u);
  const auto& x = windows[0].features;
  const double step = 2.0 / 50;
  for (int r = 1; r < x.rows(); ++r) EXPECT_NEAR(x(r, 3) - x(r - 1, 3), step, 0.02) << r;
  EXPECT_GT(x(x.rows() - 1, 3), kPi + 0.5);  // beyond what a wrapped difference could give
  RoundTrip(c, codec, {.history = 10, .horizon = 20, .stride = 20}, "synthetic yaw wrap");
  RoundTrip(c, codec, {.history = 10, .horizon = 20, .stride = 7, .pad = true}, "padded");
  RoundTrip(
      c, codec,
      {.history = 4, .horizon = 16, .stride = 15, .anchor = AnchorConvention::kFirstPrediction},
      "first-prediction anchor");
  // Negative yaw rate crossing -pi.
  RoundTrip(Synthetic(101, -2.9, -2.0, 0.4), codec, {.history = 10, .horizon = 30, .stride = 30},
            "yaw wrap down");
}

TEST(Features, RoundTripTiltedNinetyNineDegrees) {
  const Clip c = Synthetic(151, 3.0, 1.0, 99.0 * kPi / 180);
  EXPECT_NEAR(MaxTiltDeg(c), 99.0, 1.0);
  const FrameFeatures codec(FeatureLayout(true), SomeDefaultPose());
  RoundTrip(c, codec, {.history = 10, .horizon = 40, .stride = 40}, "tilted 99 deg");
  // The tilt 6D is continuous through the bend.
  const auto windows = SegmentClip(c, codec, {.history = 1, .horizon = 150, .stride = 1});
  ASSERT_EQ(windows.size(), 1u);
  const auto& x = windows[0].features;
  for (int r = 1; r < x.rows(); ++r) {
    EXPECT_LT((x.row(r).segment<6>(33) - x.row(r - 1).segment<6>(33)).norm(), 0.1) << r;
    EXPECT_LT(std::abs(x(r, 3) - x(r - 1, 3)), 0.05) << r;
  }
}

TEST(Features, ClipWithoutObject) {
  const Clip c = Synthetic(80, 0.0, 0.5, 0.3, /*object=*/false);
  const FrameFeatures with(FeatureLayout(true), SomeDefaultPose());
  const auto windows = SegmentClip(c, with, {.history = 10, .horizon = 20, .stride = 20});
  ASSERT_FALSE(windows.empty());
  for (const auto& w : windows) {
    EXPECT_FALSE(w.has_object);
    EXPECT_EQ(w.features.rightCols(9).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_FALSE(DecodeWindow(w, with).has_object());
  }
  RoundTrip(c, with, {.history = 10, .horizon = 20, .stride = 20}, "no object, 48 dims");
  const FrameFeatures without(FeatureLayout(false), SomeDefaultPose());
  RoundTrip(c, without, {.history = 10, .horizon = 20, .stride = 20}, "no object, 39 dims");
  // A 39-dim layout ignores an object the clip has.
  const Clip boxed = Synthetic(80, 0.0, 0.5, 0.3);
  const auto w39 = SegmentClip(boxed, without, {.history = 10, .horizon = 20, .stride = 20});
  EXPECT_EQ(w39[0].features.cols(), 39);
  EXPECT_FALSE(w39[0].has_object);
}

// ---- Real data -------------------------------------------------------------------------------

TEST(Features, RoundTripShardDemoWithBox) {
  const Clip demo = ReadClip(testing::DemoNpz());
  ASSERT_EQ(demo.frames(), 325);
  ASSERT_TRUE(demo.has_object());
  const double tilt = MaxTiltDeg(demo);
  std::printf("demo: max pelvis tilt %.1f deg\n", tilt);
  const int torso = demo.BodyIndex("torso_link");
  if (torso >= 0) {
    double worst = 0;
    for (int f = 0; f < demo.frames(); ++f) {
      const Eigen::Vector3d z = demo.BodyQuat(f, torso) * Eigen::Vector3d::UnitZ();
      worst = std::max(worst, std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180 / kPi);
    }
    std::printf("demo: max torso_link tilt %.1f deg\n", worst);
  }
  const robot::RobotModel model = robot::RobotModel::Load(testing::G1Xml().string());
  const FrameFeatures codec = FrameFeatures::FromJointTable(model.joints());
  EXPECT_EQ(codec.default_q(), model.joints().DefaultQ());
  RoundTrip(demo, codec, {.history = 10, .horizon = 40, .stride = 40}, "demo");
  RoundTrip(demo, codec, {.history = 10, .horizon = 40, .stride = 13}, "demo overlapping");
  RoundTrip(demo, codec, {.history = 5, .horizon = 32, .stride = 32, .pad = true}, "demo padded");
  RoundTrip(demo, codec,
            {.history = 2, .horizon = 8, .stride = 7, .anchor = AnchorConvention::kFirstPrediction},
            "demo first-prediction");
  // Joint features of the default pose are zero.
  Clip standing = SliceFrames(demo, 0, 1);
  standing.joint_pos.row(0) = model.joints().DefaultQ().transpose();
  const std::vector<int> f0 = {0};
  const RowMatrix x = codec.Encode(standing, f0, AnchorAt(standing, 0), 0);
  EXPECT_EQ(x.row(0).segment(4, kG1NumJoints).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Features, RoundTripLafanWalkFirstTenSeconds) {
  ImportOptions o;
  o.end_s = 10.0;
  const Clip walk = ImportClip(testing::LafanCsv(), o);
  ASSERT_EQ(walk.frames(), 500);
  const robot::RobotModel model = robot::RobotModel::Load(testing::G1Xml().string());
  for (bool with_object : {true, false}) {
    const FrameFeatures codec = FrameFeatures::FromJointTable(model.joints(), with_object);
    const std::string name = with_object ? "lafan 48 dims" : "lafan 39 dims";
    RoundTrip(walk, codec, {.history = 10, .horizon = 40, .stride = 40}, name);
    RoundTrip(walk, codec, {.history = 15, .horizon = 45, .stride = 20, .pad = true},
              name + " padded");
  }
  // The walk's heading changes by more than the window would show without unwrapping.
  const FrameFeatures codec = FrameFeatures::FromJointTable(model.joints(), false);
  const auto one = SegmentClip(walk, codec, {.history = 1, .horizon = 499, .stride = 1});
  ASSERT_EQ(one.size(), 1u);
  for (int r = 1; r < 500; ++r)
    EXPECT_LT(std::abs(one[0].features(r, 3) - one[0].features(r - 1, 3)), 0.2);
}

// ---- Stitching -------------------------------------------------------------------------------

TEST(Features, StitchChainsAnchorsFromEarlierWindows) {
  const Clip c = Synthetic(130, 1.0, 1.5, 0.8);
  const FrameFeatures codec(FeatureLayout(true), SomeDefaultPose());
  const WindowSpec spec{.history = 10, .horizon = 30, .stride = 30};
  std::vector<Window> windows = SegmentClip(c, codec, spec);
  ASSERT_EQ(windows.size(), 4u);  // anchors 9, 39, 69, 99; last frame 129
  // A generator knows only the first window's anchor: wrong stored anchors are ignored.
  for (size_t k = 1; k < windows.size(); ++k) {
    windows[k].anchor = AnchorPose{Eigen::Vector3d(50, -7, 3), 1.234};
  }
  const Clip chained = StitchWindows(windows, codec, spec);
  ASSERT_EQ(chained.frames(), 130);
  ExpectClose(Compare(c, chained), kTol, "chained");
  // Without chaining, the wrong anchors show.
  const Clip own = StitchWindows(windows, codec, spec, {.chain_anchors = false});
  EXPECT_GT(Compare(c, own).pos, 1.0);
  // Prediction rows win over history rows: perturb window 1's history; the result is unchanged.
  std::vector<Window> noisy = windows;
  noisy[1].features.topRows(spec.history).array() += 0.1;
  ExpectClose(Compare(c, StitchWindows(noisy, codec, spec)), kTol, "history ignored");
  // ... but its predictions are used.
  noisy[1].features(spec.history + 5, 2) += 0.1;
  EXPECT_NEAR(StitchWindows(noisy, codec, spec).root_pos(39 + 6, 2), c.root_pos(45, 2) + 0.1, 1e-9);
}

TEST(Features, StitchErrors) {
  const Clip c = Synthetic(130, 1.0, 1.5, 0.8);
  const FrameFeatures codec(FeatureLayout(true), SomeDefaultPose());
  const WindowSpec spec{.history = 10, .horizon = 30, .stride = 30};
  const std::vector<Window> windows = SegmentClip(c, codec, spec);
  ExpectError([&] { StitchWindows({}, codec, spec); }, {"no windows"});
  // Dropping window 1 leaves window 2's anchor unproduced (and a gap).
  const std::vector<Window> holes = {windows[0], windows[2]};
  ExpectError([&] { StitchWindows(holes, codec, spec); }, {"window 1", "anchor frame 69"});
  ExpectError([&] { StitchWindows(holes, codec, spec, {.chain_anchors = false}); },
              {"frame 40 uncovered"});
  std::vector<Window> bad = windows;
  bad[2].features.conservativeResize(Eigen::NoChange, 47);
  ExpectError([&] { StitchWindows(bad, codec, spec); }, {"window 2", "x47"});
  bad = windows;
  bad[1].fps = 30;
  ExpectError([&] { StitchWindows(bad, codec, spec); }, {"window 1", "30 fps"});
}

TEST(Features, BadInputErrors) {
  ExpectError([] { FrameFeatures(FeatureLayout(true), Eigen::VectorXd::Zero(28)); },
              {"28 joint angles", "29"});
  const FrameFeatures codec(FeatureLayout(true), SomeDefaultPose());
  const Clip c = Synthetic(30, 0, 0, 0);
  ExpectError([&] { SegmentClip(c, codec, {.history = 10, .horizon = 40}); },
              {"30 frames", "window of 50"});
  ExpectError([&] { SegmentClip(c, codec, {.history = 0, .horizon = 4}); },
              {"history must be >= 1"});
  ExpectError([&] { SegmentClip(c, codec, {.history = 2, .horizon = 0}); }, {"horizon"});
  ExpectError([&] { SegmentClip(c, codec, {.history = 2, .horizon = 2, .stride = 0}); },
              {"stride"});
  EXPECT_NO_THROW(SegmentClip(
      c, codec, {.history = 0, .horizon = 4, .anchor = AnchorConvention::kFirstPrediction}));
  ExpectError([&] { codec.Decode(RowMatrix::Zero(3, 39), AnchorPose{}, 50, false); },
              {"39 columns", "48"});
  RowMatrix nan = RowMatrix::Zero(3, 48);
  nan(2, 5) = std::nan("");
  ExpectError([&] { codec.Decode(nan, AnchorPose{}, 50, true); },
              {"row 2", "dimension 5", "joints.left_hip_roll_joint"});
  const std::vector<int> outside = {0, 30};
  ExpectError([&] { codec.Encode(c, outside, AnchorAt(c, 0), 0); }, {"frame 30", "30 frames"});
  ExpectError([&] { AnchorAt(c, -1); }, {"anchor frame -1"});
  // Predicted garbage decodes to finite, unit quaternions.
  RowMatrix zeros = RowMatrix::Zero(2, 48);
  const Clip z = codec.Decode(zeros, AnchorPose{}, 50, true);
  EXPECT_TRUE(z.root_quat.allFinite());
  EXPECT_NEAR(z.RootQuat(0).norm(), 1.0, 1e-12);
  EXPECT_NEAR(z.ObjectQuat(1).norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace dart::motion
