#include "dart/tracking/evaluation.h"

#include <gtest/gtest.h>

#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/tracking/playback_tracker.h"
#include "test_clips.h"

namespace dart::tracking {
namespace {

using testing::DemoClip;
using testing::StandingClip;

// Playback of the demo falls: the gate zeroes the fitness, every term is still reported, the
// achieved goal has one value per task axis and the box is the task's.
TEST(Evaluation, FallingRolloutIsGatedAndFullyReported) {
  const auto task = tasks::LoadTask("pick_place");
  PlaybackTracker tracker;
  const fitness::FitnessFunction fit;
  const EvalReport r = EvaluateReference(*task, tracker, DemoClip(), fit);
  EXPECT_TRUE(r.rollout.fell);
  EXPECT_EQ(r.fitness.fitness, 0.0);
  EXPECT_EQ(r.fitness.gate, 0.0);
  EXPECT_NE(r.fitness.gate_reason.find("fall"), std::string::npos) << r.fitness.gate_reason;
  EXPECT_EQ(r.fitness.frames_used, r.rollout.frames);
  for (double v : r.fitness.TermValues()) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  EXPECT_EQ(r.achieved_goal.size(), task->dims());
  ASSERT_TRUE(r.box.has_value());
  EXPECT_EQ(r.box->mass, task->spec().box->mass);
  EXPECT_EQ(r.rollout.rollout.metadata.at("task"), "pick_place");
  const nlohmann::json j = r.ToJson();
  EXPECT_EQ(j["fitness"]["fitness"].get<double>(), 0.0);
  EXPECT_TRUE(j["rollout"]["fell"].get<bool>());
}

// A stiff tracker standing still passes the gate with a positive fitness.
TEST(Evaluation, StandingRolloutPassesTheGate) {
  const auto task = tasks::LoadTask("none");
  PlaybackOptions stiff;
  stiff.kp_scale = 10;
  PlaybackTracker tracker(stiff);
  const fitness::FitnessFunction fit;
  const EvalReport r = EvaluateReference(*task, tracker, StandingClip(101), fit);
  EXPECT_TRUE(r.rollout.completed) << r.rollout.reason;
  EXPECT_EQ(r.fitness.gate, 1.0);
  EXPECT_GT(r.fitness.fitness, 0.0);
  EXPECT_FALSE(r.box.has_value());
  EXPECT_EQ(r.achieved_goal.size(), task->dims());
}

// Box overrides beat the clip's metadata, which beats the task's config.
TEST(Evaluation, BoxPrecedence) {
  const auto task = tasks::LoadTask("push");
  motion::Clip clip = DemoClip();
  EXPECT_EQ(ResolveBox(*task, clip, {}).mass, task->spec().box->mass);
  clip.metadata["object_mass"] = "3.5";
  clip.metadata["object_size"] = "0.3 0.3 0.25";
  tasks::BoxSpec box = ResolveBox(*task, clip, {});
  EXPECT_EQ(box.mass, 3.5);
  EXPECT_EQ(box.size.z(), 0.25);
  BoxOverrides overrides;
  overrides.mass = 1.0;
  EXPECT_EQ(ResolveBox(*task, clip, overrides).mass, 1.0);
  clip.metadata["object_size"] = "0.3 big";
  EXPECT_THROW(ResolveBox(*task, clip, {}), Error);
}

TEST(Evaluation, BoxTaskNeedsAnObject) {
  const auto task = tasks::LoadTask("push");
  PlaybackTracker tracker;
  const fitness::FitnessFunction fit;
  try {
    EvaluateReference(*task, tracker, StandingClip(10), fit);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no object pose"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dart::tracking

namespace dart::tracking {
namespace {

// Errors of a clip against itself are zero; a 3 cm pelvis shift moves the pelvis and both hands
// by 3 cm, and a box 10 cm off at the end is reported at the end.
TEST(Evaluation, TrackingErrorsMeasureTheDifference) {
  const motion::Clip demo = testing::DemoClip();
  sim::Scene scene;
  const TrackingErrors same = ComputeTrackingErrors(scene, demo, demo, 0);
  EXPECT_EQ(same.frames, demo.frames());
  EXPECT_EQ(same.pelvis_max, 0.0);
  EXPECT_EQ(same.joint_max, 0.0);
  EXPECT_NEAR(same.hand_max, 0.0, 1e-12);
  EXPECT_TRUE(same.has_box);
  EXPECT_EQ(same.box_final_error, 0.0);

  motion::Clip moved = motion::SliceFrames(demo, 10, 60);
  moved.root_pos.col(1).array() += 0.03;
  moved.object_pos(49, 0) += 0.1;
  const TrackingErrors e = ComputeTrackingErrors(scene, demo, moved, 10);
  EXPECT_EQ(e.frames, 50);
  EXPECT_NEAR(e.pelvis_mean, 0.03, 1e-9);
  EXPECT_NEAR(e.hand_mean, 0.03, 1e-9);
  EXPECT_NEAR(e.hand_max, 0.03, 1e-9);
  EXPECT_EQ(e.joint_max, 0.0);
  EXPECT_NEAR(e.box_final_error, 0.1, 1e-9);
  EXPECT_NEAR(e.box_max, 0.1, 1e-9);
  EXPECT_THROW(ComputeTrackingErrors(scene, demo, moved, demo.frames() - 10), Error);
}

}  // namespace
}  // namespace dart::tracking
