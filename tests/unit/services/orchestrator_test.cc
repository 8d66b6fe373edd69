// The orchestrator's configuration reader and resume state.
#include <gtest/gtest.h>

#include "dart/core/paths.h"
#include "dart/orchestrator/pipeline_options.h"
#include "dart/orchestrator/pipeline_services.h"
#include "dart/orchestrator/run_state.h"
#include "dart/test_support/expect_error.h"

namespace dart::orchestrator {
namespace {

using test_support::ExpectError;

TEST(PipelineOptions, ReadsTheShippedConfigurations) {
  for (const char* file : {"pipeline/ci.yaml", "pipeline/default.yaml", "pipeline/paper.yaml",
                           "pipeline/baseline.yaml", "pipeline/baseline_ci.yaml"}) {
    const PipelineOptions o = PipelineOptions::Load(ConfigPath(file).string(), {});
    EXPECT_FALSE(o.run_name.empty()) << file;
    EXPECT_TRUE(o.authored_seeds) << file;
    EXPECT_GT(o.samples, 0) << file;
    EXPECT_EQ(o.tracker, "wbc") << file;
    EXPECT_DOUBLE_EQ(o.tau_f, 1e-3) << file;  // configs/fitness/default.yaml
  }
  const PipelineOptions ci = PipelineOptions::Load(ConfigPath("pipeline/ci.yaml").string(), {});
  EXPECT_EQ(ci.task, "kick");
  EXPECT_EQ(ci.generator.model.width, 32);  // generator.set applied over generator/default.yaml
  EXPECT_EQ(ci.generator.history, 10);      // the rest as that file says
  EXPECT_EQ(ci.generator.sample.max_frames, 200);
  EXPECT_EQ(ci.run_dir, std::filesystem::path("runs") / "ci");
  // The main job: the cpu generator profile, learning from the elites' references.
  const PipelineOptions def =
      PipelineOptions::Load(ConfigPath("pipeline/default.yaml").string(), {});
  EXPECT_EQ(def.task, "pick_place");
  EXPECT_EQ(def.generator.model.width, 64);  // generator/cpu.yaml, set to 64 wide
  EXPECT_TRUE(def.generator.remaining_goal);
  EXPECT_TRUE(def.generator.train.mirror);
  EXPECT_EQ(def.pretrain_steps, 3000);
  EXPECT_EQ(def.generator.sample.max_frames, 500);
  EXPECT_EQ(def.generator_clips, trainer::ClipSource::kReference);
  EXPECT_EQ(ci.generator_clips, trainer::ClipSource::kRollout);
  // The paper's settings: g = 4, k = 10, N_sampled = 3,000.
  const PipelineOptions paper =
      PipelineOptions::Load(ConfigPath("pipeline/paper.yaml").string(), {"task=push"});
  EXPECT_EQ(paper.generations, 4);
  EXPECT_EQ(paper.iterations, 10);
  EXPECT_EQ(paper.samples, 3000);
  EXPECT_EQ(paper.task, "push");
}

TEST(PipelineOptions, OverridesAndErrors) {
  const std::string ci = ConfigPath("pipeline/ci.yaml").string();
  const PipelineOptions o = PipelineOptions::Load(
      ci, {"loop.samples=3", "task=push", "generator.set.model.width=48", "run.name=x"});
  EXPECT_EQ(o.samples, 3);
  EXPECT_EQ(o.task, "push");
  EXPECT_EQ(o.generator.model.width, 48);
  EXPECT_EQ(o.run_name, "x");
  ExpectError([&] { PipelineOptions::Load(ci, {"loop.sample=3"}); },
              {"unknown key 'loop.sample'; did you mean 'loop.samples'?"});
  ExpectError([&] { PipelineOptions::Load(ci, {"loop.samples=0"}); }, {"loop.samples"});
  ExpectError([&] { PipelineOptions::Load(ci, {"task=juggle"}); }, {"task", "juggle"});
  ExpectError([&] { PipelineOptions::Load(ci, {"eval.tracker_options.nope=1"}); }, {"nope"});
  ExpectError([&] { PipelineOptions::Load(ci, {"generator.set.model.widht=8"}); }, {"widht"});
  ExpectError([&] { PipelineOptions::Load(ci, {"run.name=a/b"}); }, {"run.name"});
  ExpectError([&] { PipelineOptions::Load(ci, {"dispatcher.max_attempts=0"}); }, {"max_attempts"});
  // The policy's retraining: trainer.policy over configs/policy/dagger.yaml.
  const PipelineOptions p =
      PipelineOptions::Load(ci, {"trainer.policy.rounds=3", "trainer.policy.set.episodes=6"});
  EXPECT_EQ(p.policy_training.rounds, 3);
  EXPECT_EQ(p.policy_training.episodes, 6);
  EXPECT_EQ(p.policy_training.hidden, (std::vector<int>{512, 256, 128}));  // the file's
  EXPECT_EQ(o.policy_training.rounds, 2);
  ExpectError([&] { PipelineOptions::Load(ci, {"trainer.policy.set.episode=6"}); }, {"episode"});
  ExpectError([&] { PipelineOptions::Load(ci, {"trainer.policy.round=6"}); }, {"round"});
  EXPECT_EQ(o.generator_clips, trainer::ClipSource::kRollout);
  EXPECT_EQ(PipelineOptions::Load(ci, {"trainer.generator_clips=reference"}).generator_clips,
            trainer::ClipSource::kReference);
  ExpectError([&] { PipelineOptions::Load(ci, {"trainer.generator_clips=seeds"}); },
              {"generator_clips", "seeds"});
  ExpectError([&] { PipelineOptions::Load(ci, {"eval.tracker=policy"}); }, {"checkpoint"});
  ExpectError([&] { PipelineOptions::Load(ci, {"seeds.authored=false"}); }, {"no seeds"});
  ExpectError(
      [&] {
        PipelineOptions::Load(ci, {"seeds.files=[{file: data/none.npz, feasible: dynamic}]"});
      },
      {"data/none.npz", "does not exist"});
}

TEST(PipelineServices, OneRegistryBuildsEveryService) {
  EXPECT_EQ(PipelineServiceNames(), (std::vector<std::string>{"archive", "trainer", "generator",
                                                              "evaluator", "orchestrator"}));
  const PipelineOptions o = PipelineOptions::Load(ConfigPath("pipeline/ci.yaml").string(), {});
  EXPECT_EQ(PipelineServiceId(o, "archive"), "ci/archive");
  EXPECT_EQ(PipelineServiceId(o, "evaluator", 2), "ci/evaluator-2");
  for (const std::string& name : PipelineServiceNames()) {
    const auto s = MakePipelineService(o, name);
    EXPECT_EQ(s->kind(), name);
    EXPECT_EQ(s->id(), PipelineServiceId(o, name));
  }
  ExpectError([&] { MakePipelineService(o, "oracle"); }, {"no pipeline service 'oracle'"});
  EXPECT_EQ(EvaluatorWorkers(o), 2);  // eval.workers
}

TEST(RunState, RoundTripsThroughJson) {
  RunState s;
  s.epoch = 3;
  s.seeded = s.pretrained = true;
  s.generator_version = 5;
  s.tracker_version = 2;
  s.next_generation = 1;
  s.next_iteration = 2;
  s.tracker_pending = true;
  s.completed_iterations = 4;
  s.elapsed_s = 12.5;
  const RunState b = RunState::FromJson(s.ToJson());
  EXPECT_EQ(b.epoch, 3);
  EXPECT_TRUE(b.seeded && b.pretrained && b.tracker_pending);
  EXPECT_EQ(b.generator_version, 5u);
  EXPECT_EQ(b.tracker_version, 2u);
  EXPECT_EQ(b.next_generation, 1);
  EXPECT_EQ(b.next_iteration, 2);
  EXPECT_EQ(b.completed_iterations, 4);
  EXPECT_EQ(b.elapsed_s, 12.5);
  EXPECT_FALSE(b.done);
  EXPECT_EQ(RunState::FromJson("").epoch, 0);
  ExpectError([] { RunState::FromJson(R"({"epoch": 1})"); }, {"stored pipeline state"});
  // A state stored before the policy's versions: version 0, the configured checkpoint.
  std::string old = s.ToJson();
  old.replace(old.find(R"(,"tracker_version":2)"), 20, "");
  EXPECT_EQ(RunState::FromJson(old).tracker_version, 0u);
}

}  // namespace
}  // namespace dart::orchestrator
