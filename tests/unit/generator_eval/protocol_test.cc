// The Table II protocol with a tiny network on slices of the shared demo: variants and goals,
// the physics of the demo itself, and a whole run (three variants, a curve, physics, quality,
// the tuning set, markdown, JSON and PNG) in seconds.
#include "dart/generator_eval/protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"
#include "dart/test_support/temp_dir.h"

namespace dart::generator_eval {
namespace {

using test_support::ExpectError;

struct Fixture {
  robot::RobotModel robot = robot::RobotModel::Load();
  std::unique_ptr<tasks::Task> task = tasks::LoadTask("pick_place");
  motion::Clip demo = motion::ReadClip(test_support::DemoNpz());
};
const Fixture& F() {
  static const Fixture f;
  return f;
}

generator::GeneratorOptions Tiny() {
  generator::GeneratorOptions o;
  o.history = 4;
  o.horizon = 8;
  o.model.width = 32;
  o.model.heads = 2;
  o.model.global_layers = 1;
  o.model.local_layers = 1;
  o.model.flat_layers = 2;
  o.model.mlp_ratio = 2.0;
  o.diffusion.train_steps = 100;
  o.train.batch = 8;
  o.train.lr = 2e-3;
  o.train.steps = 10;
  o.train.log_every = 5;
  o.sample.max_frames = 21;  // 1 start frame + 2.5 segments: about 0.4 s of physics per clip
  return o;
}

TEST(GeneratorProtocol, VariantsAndThePaperRows) {
  const generator::GeneratorOptions base = Tiny();
  EXPECT_EQ(VariantNames(), (std::vector<std::string>{"dual", "dual_no_unmask", "flat"}));
  EXPECT_EQ(VariantOptions("dual", base).model.architecture, generator::Architecture::kDual);
  EXPECT_DOUBLE_EQ(VariantOptions("dual", base).diffusion.unmask_prob, 0.5);
  EXPECT_DOUBLE_EQ(VariantOptions("dual_no_unmask", base).diffusion.unmask_prob, 0.0);
  EXPECT_EQ(VariantOptions("flat", base).model.architecture, generator::Architecture::kFlat);
  ExpectError([&] { VariantOptions("dual_no_umask", base); }, {"did you mean 'dual_no_unmask'"});

  ASSERT_EQ(PaperTableII().size(), 3u);
  EXPECT_DOUBLE_EQ(PaperTableII()[0].goal_error, 0.115);
  EXPECT_DOUBLE_EQ(PaperTableII()[2].success, 0.25);
}

// The demo through the physics side: the default tracker carries its box to the end, and the
// goal reached in physics is near the demo's own.
TEST(GeneratorProtocol, TheDemoInPhysics) {
  EvalOptions options;
  const EvalSet set = EvaluateClips({F().demo}, *F().task, F().robot, options);
  ASSERT_EQ(set.results.size(), 1u);
  const GoalResult& r = set.results[0];
  ASSERT_TRUE(r.physics);
  ASSERT_TRUE(r.physics->error.empty()) << r.physics->error;
  std::printf(
      "measured demo in physics: tracked %.2f of %.2f s, goal error %.3f m, box lift %.2f "
      "m, fitness %.4g\n",
      r.physics->tracked_s, r.physics->clip_s, r.physics->goal_error, r.physics->box_lift,
      r.physics->fitness);
  EXPECT_TRUE(r.physics->completed) << r.physics->reason;
  EXPECT_NEAR(r.kinematic.goal_error, 0.0, 1e-12);  // its own goal
  EXPECT_LT(r.physics->goal_error, 0.3);
  EXPECT_GT(r.physics->box_lift, 0.4);
  EXPECT_DOUBLE_EQ(set.summary.tracked_share, 1.0);
  ASSERT_TRUE(r.quality);
  EXPECT_GT(r.quality->airborne_frames, 150);
}

TEST(GeneratorProtocol, ATinyRunEndToEnd) {
  const std::filesystem::path dir = test_support::MakeTempDir("generator_protocol");
  const std::vector<motion::Clip> clips = {motion::SliceFrames(F().demo, 0, 120),
                                           motion::SliceFrames(F().demo, 100, 220)};
  ProtocolOptions options;
  options.goals = 2;
  options.seed = 3;
  options.tune_seed = 4;
  options.eval_every = 5;
  options.eval.threads = 2;
  options.output = dir;
  std::vector<std::string> stages;
  int steps_seen = 0;
  ProtocolObserver observer;
  observer.on_stage = [&](const std::string& v, const std::string& what) {
    stages.push_back(v + ": " + what);
  };
  observer.on_train_step = [&](const std::string&, int, int) { ++steps_seen; };
  const ProtocolResult r = RunProtocol(clips, *F().task, F().robot, Tiny(), options, observer);
  EXPECT_EQ(steps_seen, 30);  // 3 variants x 10 steps
  ASSERT_EQ(r.variants.size(), 3u);
  ASSERT_TRUE(r.seeds);
  EXPECT_EQ(r.seeds->results.size(), 2u);
  // The default goal set: the span of the training clips' own goals.
  EXPECT_EQ(r.region.set, GoalSet::kSeedSpan);
  EXPECT_EQ(r.region.seed_goals, 2);
  EXPECT_EQ(r.goals,
            ProtocolGoals(
                *F().task,
                MakeGoalRegion(*F().task, GoalSet::kSeedSpan, SeedGoals(*F().task, clips)), 2, 3));
  for (const Eigen::VectorXd& g : r.goals) EXPECT_TRUE(r.region.Contains(g));
  for (const VariantResult& v : r.variants) {
    EXPECT_EQ(v.steps, 10);
    EXPECT_GT(v.train_s, 0.0);
    EXPECT_TRUE(std::filesystem::exists(dir / (v.name + ".pt"))) << v.name;
    EXPECT_TRUE(std::filesystem::exists(dir / v.name / "goal_01.npz")) << v.name;
    ASSERT_EQ(v.report.results.size(), 2u);
    ASSERT_TRUE(v.tune);
    EXPECT_EQ(v.tune->seed, 4u);
    for (const GoalResult& g : v.report.results) {
      EXPECT_EQ(g.frames, 21);  // no goal is reached in 20 frames: the length limit
      ASSERT_TRUE(g.physics);
      EXPECT_TRUE(g.physics->error.empty()) << g.physics->error;
      EXPECT_GT(g.physics->tracked_s, 0.0);
      EXPECT_EQ(g.physics->achieved_goal.size(), 2);
      ASSERT_TRUE(g.quality);
      EXPECT_NEAR(g.quality->duration_s, 0.4, 1e-9);
    }
    const EvalSummary& s = v.report.summary;
    EXPECT_TRUE(s.has_physics);
    EXPECT_GE(s.tracked_share, 0.0);
    EXPECT_LE(s.tracked_share, 1.0);
    EXPECT_NEAR(
        s.kinematic.goal_error,
        0.5 * (v.report.results[0].kinematic.goal_error + v.report.results[1].kinematic.goal_error),
        1e-12);
    EXPECT_GT(s.sample_s, 0.0);
    EXPECT_GT(s.physics_s, 0.0);
    // The curve: the dual variant only, at step 5 and at the end.
    if (v.name == "dual") {
      ASSERT_EQ(v.curve.size(), 2u);
      EXPECT_EQ(v.curve[0].step, 5);
      EXPECT_EQ(v.curve[1].step, 10);
      EXPECT_LT(v.curve[0].train_s, v.curve[1].train_s);
      EXPECT_TRUE(std::filesystem::exists(dir / "dual_step000005.pt"));
    } else {
      EXPECT_TRUE(v.curve.empty());
    }
  }
  // The same seed gives the same goals and the same samples: the dual clips of the report set
  // equal those of an evaluation of its saved checkpoint.
  const generator::Generator dual = generator::Generator::Load(dir / "dual.pt");
  ProtocolOptions again = options;
  again.tune_seed.reset();
  again.output.clear();
  again.eval.physics = false;
  again.evaluate_seeds = false;  // the seeds only define the goal set
  ExpectError([&] { EvaluateTrained(dual, "x", {}, *F().task, F().robot, again); },
              {"seed_span", "--clips", "seed_range"});
  const ProtocolResult e = EvaluateTrained(dual, "dual_again", clips, *F().task, F().robot, again);
  ASSERT_EQ(e.variants.size(), 1u);
  EXPECT_FALSE(e.seeds);
  EXPECT_EQ(e.goals, r.goals);
  // Or the goals that span the region given directly (ablate/evaluate --span-clips).
  again.span_goals = SeedGoals(*F().task, clips);
  again.goals = 1;
  EXPECT_EQ(EvaluateTrained(dual, "x", {}, *F().task, F().robot, again).goals[0], r.goals[0]);
  EXPECT_FALSE(e.variants[0].report.summary.has_physics);
  EXPECT_NEAR(e.variants[0].report.summary.kinematic.goal_error,
              r.variants[0].report.summary.kinematic.goal_error, 1e-9);
  // Trained elsewhere: no loss or training time of its own in the table.
  const std::string emd = ProtocolMarkdown(e);
  EXPECT_NE(emd.find("| dual_again |"), std::string::npos) << emd;
  EXPECT_NE(emd.find(" - | - |"), std::string::npos) << emd;

  const std::string md = ProtocolMarkdown(r);
  for (const char* s :
       {"| dual |", "| dual_no_unmask |", "| flat |", "dual-branch (paper) | 0.115",
        "single-branch (paper) | 0.316", "In physics", "Kinematic quality", "| seeds |",
        "Tuning goal set (goal seed 4)", "Along the training (dual)", "goal set seed_span"}) {
    EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
  }
  const nlohmann::json j = ProtocolJson(r);
  EXPECT_EQ(j["variants"].size(), 3u);
  EXPECT_EQ(j["variants"][0]["curve"].size(), 2u);
  EXPECT_EQ(j["variants"][0]["report"]["clips"].size(), 2u);
  EXPECT_TRUE(j["variants"][0]["report"]["clips"][0]["physics"].contains("completed"));
  const std::filesystem::path png = dir / "curve.png";
  WriteCurvePng(r.variants[0], png, "tiny");
  EXPECT_GT(std::filesystem::file_size(png), 2000u);
  ExpectError([&] { WriteCurvePng(r.variants[1], png, "x"); }, {"no checkpoint evaluations"});
  EXPECT_FALSE(stages.empty());

  ProtocolOptions bad = options;
  bad.variants = {"dual", "flatt"};
  ExpectError([&] { RunProtocol(clips, *F().task, F().robot, Tiny(), bad); },
              {"unknown variant 'flatt'", "did you mean 'flat'"});
  const auto none = tasks::LoadTask("none");
  ExpectError([&] { RunProtocol(clips, *none, F().robot, Tiny(), options); }, {"has no box"});
}

}  // namespace
}  // namespace dart::generator_eval
