// IK over a real clip: the first 2 s of the shared OMOMO box demo with the pelvis moved 2 cm
// forward and both feet held where the demo has them.
#include "dart/kinematics/clip_ik.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>

#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/test_support/shared_data.h"
#include "ik_test_util.h"

namespace dart::kinematics {
namespace {

TEST(ClipIkTest, PelvisShiftKeepsDemoFeet) {
  const std::filesystem::path demo = test_support::DemoNpz();
  ASSERT_TRUE(std::filesystem::exists(demo)) << demo;
  const robot::RobotModel robot = robot::RobotModel::Load();
  const motion::Clip full = motion::ReadClip(demo);
  const int frames = std::min(full.frames(), static_cast<int>(std::lround(2.0 * full.fps)) + 1);
  const motion::Clip ref = motion::SliceFrames(full, 0, frames);
  ASSERT_GT(ref.frames(), 10);

  WholeBodyIk ik(robot);
  const Eigen::Vector3d shift(0.02, 0.0, 0.0);
  auto problem = [&](int, const motion::Clip&, const Eigen::VectorXd& q) {
    IkProblem p;
    for (const char* site : {"left_foot", "right_foot"}) {
      for (const Target& t : ik.HoldSitePose(q, site)) p.targets.push_back(t);
    }
    // The feet weigh 1, the pelvis 0.01: where the demo's leg is near full stretch the shifted
    // pelvis is out of reach and the pelvis gives way, not the foot.
    p.targets.push_back(Target::BodyPosition("pelvis", ik.BodyPosition(q, "pelvis") + shift, 0.01));
    p.targets.push_back(Target::BodyOrientation("pelvis", ik.BodyOrientation(q, "pelvis"), 0.01));
    return p;
  };
  const auto start = std::chrono::steady_clock::now();
  const ClipIkResult out = SolveClip(ik, ref, problem);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  // Frames that do not converge are those where the pelvis could not be shifted all the way
  // (the feet are held): they are few, and each names the pelvis as the unmet target.
  EXPECT_LT(out.failed_frames, ref.frames() / 5) << out.FailureReport();
  // (On this demo: frames 89-96 and 100, where the left ankle roll joint is on its limit.)
  std::string failed;
  for (size_t t = 0; t < out.frames.size(); ++t) {
    const IkResult& r = out.frames[t];
    if (!r.converged) {
      EXPECT_GT(r.residuals[4].value, 1e-3) << FormatResiduals(r);
      failed += ' ';
      failed += std::to_string(t);
    }
  }
  std::printf("[ clip ik ] frames not converged:%s\n", failed.c_str());
  if (out.failed_frames > 0) {
    const std::string report = out.FailureReport();
    EXPECT_NE(report.find("pelvis position"), std::string::npos) << report;
    EXPECT_EQ(std::count(report.begin(), report.end(), '\n'), std::min(out.failed_frames, 11));
  }
  ASSERT_EQ(out.clip.frames(), ref.frames());

  ik_test::Fk fk_ref(robot), fk_new(robot);
  const int pelvis = robot.bodies().pelvis;
  double worst_foot = 0.0, worst_shift = 0.0, mean_shift_x = 0.0;
  int soft_frames = 0;  // frames where the pelvis gave way by more than 1 mm
  int iterations = 0;
  for (int t = 0; t < ref.frames(); ++t) {
    fk_ref.Set(ClipFrameQpos(robot, ref, t));
    fk_new.Set(ClipFrameQpos(robot, out.clip, t));
    for (int s : {robot.sites().left_foot, robot.sites().right_foot}) {
      const double err = (fk_new.SitePos(s) - fk_ref.SitePos(s)).norm();
      EXPECT_LT(err, 2e-3) << "frame " << t;
      worst_foot = std::max(worst_foot, err);
    }
    const Eigen::Vector3d moved = fk_new.BodyPos(pelvis) - fk_ref.BodyPos(pelvis);
    const double shift_err = (moved - shift).head<2>().norm();
    EXPECT_LT(shift_err, out.frames[static_cast<size_t>(t)].converged ? 1e-3 : 2.5e-2)
        << "frame " << t;
    worst_shift = std::max(worst_shift, shift_err);
    mean_shift_x += moved.x() / ref.frames();
    if (shift_err > 1e-3) ++soft_frames;
    for (const robot::JointInfo& j : robot.joints()) {
      EXPECT_GE(out.clip.joint_pos(t, j.index), j.lower) << j.name << " frame " << t;
      EXPECT_LE(out.clip.joint_pos(t, j.index), j.upper) << j.name << " frame " << t;
    }
    iterations += out.frames[static_cast<size_t>(t)].iterations;
  }
  EXPECT_NEAR(mean_shift_x, shift.x(), 3e-3);
  // The object, contacts and timing are untouched; body states follow the new pose.
  EXPECT_EQ(out.clip.fps, ref.fps);
  EXPECT_EQ(out.clip.object_pos, ref.object_pos);
  EXPECT_EQ(out.clip.object_quat, ref.object_quat);
  EXPECT_EQ(out.clip.contacts, ref.contacts);
  if (ref.has_bodies()) {
    const int b = out.clip.BodyIndex("pelvis");
    ASSERT_GE(b, 0);
    fk_new.Set(ClipFrameQpos(robot, out.clip, 0));
    EXPECT_LT((out.clip.BodyPos(0, b) - fk_new.BodyPos(pelvis)).norm(), 1e-9);
  } else {
    EXPECT_FALSE(out.clip.has_bodies());
  }
  std::printf("[ clip ik ] reference has body states: %s\n", ref.has_bodies() ? "yes" : "no");
  std::printf(
      "[ timing ] clip: %d frames at %.0f fps, %.1f ms total, %.3f ms per frame, %.1f iterations "
      "per frame; worst foot error %.2e m, worst pelvis x-y shift error %.2e m (%d frames over "
      "1 mm), mean pelvis x shift %.4f m, %d frames not converged\n",
      ref.frames(), ref.fps, ms, ms / ref.frames(), static_cast<double>(iterations) / ref.frames(),
      worst_foot, worst_shift, soft_frames, mean_shift_x, out.failed_frames);
}

TEST(ClipIkTest, EmptyClipFails) {
  const robot::RobotModel robot = robot::RobotModel::Load();
  WholeBodyIk ik(robot);
  motion::Clip empty;
  EXPECT_THROW(
      SolveClip(ik, empty,
                [](int, const motion::Clip&, const Eigen::VectorXd&) { return IkProblem{}; }),
      Error);
}

}  // namespace
}  // namespace dart::kinematics
