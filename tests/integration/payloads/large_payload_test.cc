// The largest payloads of the loop between real processes, without a shared file system
// (docs/topics.md, "Large payloads"), over the loopback profile on this test's own domain:
//   - the longest clip the shipped pipeline configurations let the generator make (the largest
//     generator.max_frames of ci, default and paper.yaml), with the object and four contact
//     columns, as an EvalJob to a `dart serve echo` process, which sends it back as the rollout
//     and the reference of its EvalResult (the two clips of an elite candidate's result);
//   - the paper's full-size generator (paper.yaml) as a checkpoint inside a ModelUpdate to a
//     `dart serve generator` process, which checks its SHA-256, writes and loads it; the same
//     bytes with one bit flipped are rejected.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "dart/core/child_process.h"
#include "dart/dds/pubsub.h"
#include "dart/dds/topics.h"
#include "dart/generator/generator.h"
#include "dart/orchestrator/pipeline_options.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/synthetic_clip.h"
#include "dart/test_support/temp_dir.h"
#include "dart/test_support/test_domain.h"
#include "dart/wire/clip_message.h"
#include "dart/wire/model_message.h"
#include "evalPubSubTypes.h"
#include "modelPubSubTypes.h"

namespace dart {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using std::chrono::seconds;

std::string PipelineConfig(const std::string& name) {
  return std::string(DART_SOURCE_DIR) + "/configs/pipeline/" + name + ".yaml";
}

// Polls `ok` every 50 ms; false on timeout.
bool WaitUntil(const std::function<bool()>& ok, seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(milliseconds(50));
  }
  return ok();
}

TEST(LargePayloads, LongestClipGoesToAnotherProcessAndComesBackAsAnEliteResult) {
  int longest = 0;
  for (const char* name : {"ci", "default", "paper"}) {
    longest = std::max(
        longest,
        orchestrator::PipelineOptions::Load(PipelineConfig(name), {}).generator.sample.max_frames);
  }
  ASSERT_GE(longest, 1500);  // paper.yaml keeps the generator's default length limit (30 s)
  const fs::path dir = test_support::MakeTempDir("large_payload_clip");
  const int domain = dds::testing::TestDomain();
  ChildProcess echo({DART_BIN, "serve", "echo", "--id", "payload-echo", "--domain",
                     std::to_string(domain), "--profile", "loopback"},
                    dir / "echo.log");
  auto participant = dds::testing::LoopbackParticipant("large payload test");
  dds::Subscriber<dart::msg::EvalResultPubSubType> results(participant, dds::topics::kEvalResults,
                                                           dds::TopicClass::kWork);
  dds::Publisher<dart::msg::EvalJobPubSubType> jobs(participant, dds::topics::kEvalJobs,
                                                    dds::TopicClass::kWork);
  ASSERT_TRUE(jobs.WaitForReaders(1, milliseconds(30000))) << echo.Log();
  ASSERT_TRUE(results.WaitForWriters(1, milliseconds(30000))) << echo.Log();

  const motion::Clip clip = test_support::TestClip(longest, true, true);
  dart::msg::EvalJob job;
  job.job_id("large/g0/i0/e1/c0000");
  job.worker_id("payload-echo");
  job.task("pick_place");
  job.attempt(1);
  job.goal({1.5, -0.25});
  job.clip(wire::ToMessage(clip));
  const size_t job_bytes = dart::msg::EvalJob::getCdrSerializedSize(job);
  EXPECT_GT(job_bytes, static_cast<size_t>(longest) * 47 * 4);  // 47 floats a frame
  jobs.Write(job);

  ASSERT_TRUE(results.WaitForData(milliseconds(30000))) << echo.Log();
  const auto result = results.Take();
  ASSERT_TRUE(result.has_value());
  const size_t result_bytes = dart::msg::EvalResult::getCdrSerializedSize(*result);
  fmt::print("{} frames: EvalJob {} KB, EvalResult {} KB\n", longest, job_bytes / 1000,
             result_bytes / 1000);
  EXPECT_GT(result_bytes, 2 * job_bytes - 10'000);
  EXPECT_EQ(result->job_id(), job.job_id());
  ASSERT_EQ(result->rollout().size(), 1u);
  ASSERT_EQ(result->reference().size(), 1u);
  test_support::ExpectSameClip(clip, wire::FromMessage(result->rollout()[0], "rollout"));
  test_support::ExpectSameClip(clip, wire::FromMessage(result->reference()[0], "reference"));
  EXPECT_EQ(echo.Terminate(seconds(10)), 0) << echo.Log();
}

TEST(LargePayloads, FullSizeGeneratorCheckpointReachesAnotherProcessVerified) {
  const fs::path dir = test_support::MakeTempDir("large_payload_model");
  const int domain = dds::testing::TestDomain();
  const std::vector<std::string> overrides = {
      "run.dir=" + dir.string(), "dds.domain=" + std::to_string(domain), "dds.profile=loopback"};
  const orchestrator::PipelineOptions paper =
      orchestrator::PipelineOptions::Load(PipelineConfig("paper"), overrides);

  // The paper's network, as the trainer saves it (weights, EMA weights, optimiser state).
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask(paper.task);
  const robot::RobotModel robot = robot::RobotModel::Load();
  const generator::Generator gen(
      paper.generator, motion::FrameFeatures::FromJointTable(robot.joints(), task->has_box()),
      *task);
  const fs::path checkpoint = dir / "generator_paper.pt";
  gen.Save(checkpoint);
  dart::msg::ModelUpdate update;
  update.kind(dart::msg::ModelKind::MODEL_GENERATOR);
  update.version(1);
  update.format("dart-generator");
  update.run_name(paper.run_name);
  update.note("paper.yaml's network, untrained");
  wire::SetModelBytes(checkpoint, update);
  fmt::print("paper generator: {} parameters, checkpoint {:.1f} MB\n", gen.parameter_count(),
             static_cast<double>(update.bytes().size()) / 1e6);
  EXPECT_GT(update.bytes().size(), 1'000'000u);

  std::vector<std::string> argv = {DART_BIN, "serve", "generator", "--config",
                                   PipelineConfig("paper")};
  for (const std::string& o : overrides) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  ChildProcess generator(argv, dir / "generator.log");
  auto participant = dds::testing::LoopbackParticipant("large payload test");
  dds::Publisher<dart::msg::ModelUpdatePubSubType> models(participant, dds::topics::kModels,
                                                          dds::TopicClass::kModels);
  ASSERT_TRUE(models.WaitForReaders(1, milliseconds(30000))) << generator.Log();
  models.Write(update);

  const fs::path received = paper.run_dir / "checkpoints" / "received";
  ASSERT_TRUE(
      WaitUntil([&] { return generator.Log().find("loaded model version 1") != std::string::npos; },
                seconds(120)))
      << generator.Log();
  ASSERT_TRUE(fs::exists(received / "generator_v1.pt"));
  EXPECT_EQ(wire::Sha256Hex(wire::ReadFileBytes(received / "generator_v1.pt")),
            update.sha256().to_string());
  EXPECT_EQ(wire::ReadFileBytes(received / "generator_v1.pt"), update.bytes());

  // The same bytes, one bit flipped, announced with the old SHA-256: rejected, nothing written.
  dart::msg::ModelUpdate bad = update;
  bad.version(2);
  bad.bytes()[bad.bytes().size() / 2] ^= 1;
  models.Write(bad);
  ASSERT_TRUE(WaitUntil(
      [&] { return generator.Log().find("model update 2 rejected") != std::string::npos; },
      seconds(120)))
      << generator.Log();
  EXPECT_FALSE(fs::exists(received / "generator_v2.pt"));
  EXPECT_EQ(generator.Terminate(seconds(20)), 0) << generator.Log();
}

}  // namespace
}  // namespace dart
