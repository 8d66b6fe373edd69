// The evaluator's job evaluation: a job built from the shared demo gives the result
// tracking::EvaluateReference gives for the same clip (the same fitness, bit for bit), carries
// its rollout and reference only as an elite candidate, and turns every bad input into an
// error result instead of an exception.
#include <gtest/gtest.h>

#include "dart/evaluator/job_evaluation.h"
#include "dart/motion/clip_io.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/shared_data.h"
#include "dart/tracking/evaluation.h"
#include "dart/tracking/tracker.h"
#include "dart/wire/clip_message.h"
#include "dart/wire/result_message.h"

namespace dart::evaluator {
namespace {

dart::msg::EvalJob DemoJob(double tau_f) {
  dart::msg::EvalJob job;
  job.job_id("t/g0/i0/e1/c0000");
  job.worker_id("t/evaluator-0");
  job.run_name("t");
  job.task("pick_place");
  job.tracker("wbc");
  job.tracker_config("start_filtered: false\n");  // as dart seeds evaluate tracks the demo
  job.tau_f(tau_f);
  job.attempt(1);
  job.generation(0);
  job.iteration(0);
  job.goal({1.4, -0.3});
  job.zone(dart::msg::GoalZone::ZONE_EXPLORE);
  job.source(dart::msg::ClipSource::SOURCE_GENERATED);
  job.clip(wire::ToMessage(motion::ReadClip(test_support::DemoNpz())));
  return job;
}

TEST(JobEvaluator, GivesWhatEvaluateReferenceGivesAndSendsAnEliteCandidatesClips) {
  JobEvaluator evaluator("", "");
  const dart::msg::EvalJob job = DemoJob(1e-3);
  const dart::msg::EvalResult m = evaluator.Evaluate(job, "t/evaluator-0");
  EXPECT_EQ(m.error(), "");
  EXPECT_EQ(m.job_id(), job.job_id());
  EXPECT_EQ(m.worker_id(), "t/evaluator-0");
  EXPECT_EQ(m.attempt(), 1u);
  EXPECT_EQ(m.zone(), dart::msg::GoalZone::ZONE_EXPLORE);
  EXPECT_EQ(m.goal(), job.goal());
  // The same clip as it arrives (float32), evaluated directly.
  motion::Clip reference = wire::FromMessage(job.clip(), "direct");
  const robot::RobotModel robot = robot::RobotModel::Load();
  motion::ComputeForwardKinematics(robot.model(), reference);
  const auto task = tasks::LoadTask("pick_place");
  const auto tracker =
      tracking::MakeTracker("wbc", Config::Parse("start_filtered: false\n", "test"));
  const tracking::EvalReport r =
      tracking::EvaluateReference(*task, *tracker, reference, evaluator.fitness());
  EXPECT_EQ(m.fitness(), r.fitness.fitness);
  EXPECT_EQ(m.terms().obj(), r.fitness.obj.value);
  EXPECT_EQ(m.fell(), r.rollout.fell);
  EXPECT_EQ(m.tracked_duration_s(), r.rollout.tracked_duration);
  ASSERT_EQ(m.achieved_goal().size(), 2u);
  EXPECT_EQ(m.achieved_goal()[0], r.achieved_goal(0));
  // The demo is tracked to the end with fitness 3.4e-3 (docs/archive.md): above tau_f 1e-3, so
  // the rollout and the reference come along for the archive.
  EXPECT_FALSE(m.fell());
  EXPECT_GT(m.fitness(), 1e-3);
  ASSERT_EQ(m.rollout().size(), 1u);
  ASSERT_EQ(m.reference().size(), 1u);
  const wire::ResultWithClips back = wire::FromMessage(m);
  EXPECT_EQ(back.rollout->frames(), r.rollout.rollout.frames());
  EXPECT_EQ(back.rollout->contact_names, r.rollout.rollout.contact_names);
  EXPECT_EQ(back.reference->frames(), reference.frames());
  EXPECT_GT(m.wall_time_s(), 0);
}

TEST(JobEvaluator, NoClipsBelowTauF) {
  JobEvaluator evaluator("", "");
  const dart::msg::EvalResult m = evaluator.Evaluate(DemoJob(0.5), "w");
  EXPECT_EQ(m.error(), "");
  EXPECT_LT(m.fitness(), 0.5);
  EXPECT_TRUE(m.rollout().empty());
  EXPECT_TRUE(m.reference().empty());
}

TEST(JobEvaluator, BadInputsBecomeErrorResults) {
  JobEvaluator evaluator("", "");
  dart::msg::EvalJob job = DemoJob(1e-3);
  job.clip().joint_pos().pop_back();
  EXPECT_NE(evaluator.Evaluate(job, "w").error().find("joint_pos has"), std::string::npos);
  job = DemoJob(1e-3);
  job.task("juggle");
  EXPECT_NE(evaluator.Evaluate(job, "w").error().find("juggle"), std::string::npos);
  job = DemoJob(1e-3);
  job.tracker("telepathy");
  EXPECT_NE(evaluator.Evaluate(job, "w").error().find("telepathy"), std::string::npos);
  job = DemoJob(1e-3);
  job.tracker_config("no_such_option: 1\n");
  EXPECT_NE(evaluator.Evaluate(job, "w").error().find("no_such_option"), std::string::npos);
  // A candidate the generator could not make carries its reason, not frames.
  job = DemoJob(1e-3);
  job.clip(dart::msg::MotionClip());
  job.clip().metadata_json(R"({"error": "generator: the model has no start frames"})");
  const dart::msg::EvalResult m = evaluator.Evaluate(job, "w");
  EXPECT_EQ(m.error(), "generator: the model has no start frames");
  EXPECT_EQ(m.job_id(), job.job_id());
}

}  // namespace
}  // namespace dart::evaluator
