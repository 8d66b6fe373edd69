// The trainer's training set (per-bin balancing) on a real archive, its checkpoint numbering,
// and the trainer and generator services over real DDS: a TrainRequest answered by a
// ModelUpdate whose bytes match their SHA-256, loaded by the generator service, which then
// turns a GoalBatch into candidates on dart/eval/candidates; the tracker step with the `policy`
// tracker: DAgger warm started from the run's policy, published as a ModelUpdate that an
// evaluator service takes and tracks the jobs naming that version with.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <thread>

#include "dart/archive/archive.h"
#include "dart/archive/elite_rule.h"
#include "dart/archive/task_settings.h"
#include "dart/curriculum/curriculum_options.h"
#include "dart/dds/topics.h"
#include "dart/evaluator/evaluator_service.h"
#include "dart/evaluator/job_evaluation.h"
#include "dart/generator_service/generator_service.h"
#include "dart/motion/clip_io.h"
#include "dart/policy/mlp_policy.h"
#include "dart/report/run_report.h"
#include "dart/sim/scene.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"
#include "dart/test_support/synthetic_clip.h"
#include "dart/test_support/temp_dir.h"
#include "dart/test_support/test_domain.h"
#include "dart/trainer/trainer_service.h"
#include "dart/trainer/training_set.h"
#include "dart/wire/clip_message.h"
#include "dart/wire/model_message.h"

namespace dart::trainer {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using std::chrono::seconds;

// A pick-and-place rollout carrying the box by (dx, dy), with some arm motion.
motion::Clip Carry(double dx, double dy, int frames = 80) {
  return test_support::CarryClip(dx, dy, frames, /*arm_motion=*/true);
}

// Every sample of a topic, as a real subscriber on `participant` receives it.
template <typename PubSub>
class Received {
 public:
  using Message = typename PubSub::type;
  Received(const std::shared_ptr<dds::Participant>& participant, const std::string& topic,
           dds::TopicClass topic_class)
      : subscriber_(participant, topic, topic_class, Callbacks()) {}
  std::vector<Message> Samples() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }

 private:
  typename dds::Subscriber<PubSub>::Callbacks Callbacks() {
    typename dds::Subscriber<PubSub>::Callbacks cb;
    cb.on_sample = [this](const Message& m, const dds::fdds::SampleInfo&) {
      std::lock_guard<std::mutex> lock(mutex_);
      samples_.push_back(m);
    };
    return cb;
  }
  mutable std::mutex mutex_;
  std::vector<Message> samples_;
  dds::Subscriber<PubSub> subscriber_;
};

// Polls `done` every 20 ms for up to 60 s.
template <typename F>
bool WaitUntil(F done) {
  for (int i = 0; i < 3000; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return false;
}

// An archive in `run_dir` with elites carrying the box by each displacement, fitness given;
// with `references`, each elite's reference carries it 10 % further than its rollout.
void FillArchive(const fs::path& run_dir,
                 const std::vector<std::tuple<std::string, double, double, double>>& elites,
                 bool references = false) {
  archive::Archive a = archive::Archive::Open(report::ArchivePath(run_dir));
  const auto task = tasks::LoadTask("pick_place");
  const archive::TaskSettings settings = archive::TaskSettings::FromTask(
      *task, curriculum::CurriculumOptions::LoadDefault("pick_place"), 1e-3);
  archive::StoreTaskSettings(a, settings);
  std::vector<motion::Clip> clips, refs;
  clips.reserve(elites.size());
  refs.reserve(elites.size());
  std::vector<archive::Entry> entries;
  for (const auto& [id, fitness, dx, dy] : elites) {
    clips.push_back(Carry(dx, dy));
    refs.push_back(Carry(1.1 * dx, 1.1 * dy));
    archive::Entry e;
    e.result.job_id = id;
    e.result.task = "pick_place";
    e.result.fitness = e.result.product = fitness;
    e.result.gate = 1;
    const Eigen::VectorXd g = task->AchievedGoal(clips.back());
    e.result.achieved_goal = {g(0), g(1)};
    archive::ApplyEliteRule(settings.Grid(), 1e-3, e.result);
    e.rollout = &clips.back();
    e.reference = references ? &refs.back() : &clips.back();
    entries.push_back(e);
  }
  a.InsertBatch(entries);
}

TEST(TrainingSet, AtMostMaxPerBinTheFittestFirst) {
  const auto dir = test_support::MakeTempDir("trainer_set");
  // Five elites in the bin of (1.00, 0.00), one in another bin.
  FillArchive(dir, {{"a", 0.1, 1.0, 0.0},
                    {"b", 0.5, 1.001, 0.0},
                    {"c", 0.3, 1.002, 0.001},
                    {"d", 0.2, 1.003, 0.0},
                    {"e", 0.4, 1.001, 0.002},
                    {"f", 0.05, -1.0, 0.5}});
  const archive::Archive a = archive::Archive::Open(report::ArchivePath(dir));
  const TrainingSet set = SelectTrainingSet(a, "pick_place", 2);
  EXPECT_EQ(set.elites, 6);
  EXPECT_EQ(set.bins, 2);
  ASSERT_EQ(set.clips.size(), 3u);
  std::set<std::string> chosen;
  for (const int64_t id : set.elite_ids) {
    for (const auto& e : a.Elites()) {
      if (e.id == id) chosen.insert(e.job_id);
    }
  }
  EXPECT_EQ(chosen, (std::set<std::string>{"b", "e", "f"}));
  EXPECT_THROW(SelectTrainingSet(a, "kick", 2), Error);
}

TEST(TrainingSet, ReferencesOrRolloutsOfTheSameElites) {
  const auto dir = test_support::MakeTempDir("trainer_refs");
  FillArchive(dir, {{"a", 0.3, 1.0, 0.0}, {"b", 0.2, 0.5, -0.5}}, /*references=*/true);
  const archive::Archive a = archive::Archive::Open(report::ArchivePath(dir));
  const auto task = tasks::LoadTask("pick_place");
  const TrainingSet rollouts = SelectTrainingSet(a, "pick_place", 4, ClipSource::kRollout);
  const TrainingSet refs = SelectTrainingSet(a, "pick_place", 4, ClipSource::kReference);
  ASSERT_EQ(rollouts.clips.size(), 2u);
  ASSERT_EQ(refs.clips.size(), 2u);
  EXPECT_EQ(rollouts.references, 0);
  EXPECT_EQ(refs.references, 2);
  EXPECT_EQ(refs.elite_ids, rollouts.elite_ids);
  for (size_t i = 0; i < 2; ++i) {
    const Eigen::VectorXd r = task->AchievedGoal(rollouts.clips[i]);
    const Eigen::VectorXd f = task->AchievedGoal(refs.clips[i]);
    EXPECT_NEAR(f.head(2).norm(), 1.1 * r.head(2).norm(), 1e-3) << i;
  }
  EXPECT_EQ(ParseClipSource("reference"), ClipSource::kReference);
  test_support::ExpectError([] { ParseClipSource("rollouts"); },
                            {"generator_clips 'rollouts'", "rollout or reference"});
}

TEST(Checkpoints, TheLatestIsTheHighestVersion) {
  const auto dir = test_support::MakeTempDir("trainer_ckpt");
  EXPECT_FALSE(LatestCheckpoint(dir / "none").has_value());
  for (const char* f : {"generator_v3.pt", "generator_v12.pt", "generator_v7.pt.part",
                        "generator_vx.pt", "notes.txt"}) {
    std::ofstream(dir / f) << "x";
  }
  const auto latest = LatestCheckpoint(dir);
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(latest->first, 12u);
  EXPECT_EQ(latest->second.filename(), "generator_v12.pt");
  std::ofstream(dir / "policy_v4.npz") << "x";
  std::ofstream(dir / "policy_v5.part.npz") << "x";
  const auto policy = LatestCheckpoint(dir, "policy", ".npz");
  ASSERT_TRUE(policy.has_value());
  EXPECT_EQ(policy->first, 4u);
}

TEST(CandidateSeed, DependsOnTheIdAndTheSeedOnly) {
  using generator_service::CandidateSeed;
  EXPECT_EQ(CandidateSeed(1, "r/g0/i1/e1/c0003"), CandidateSeed(1, "r/g0/i1/e1/c0003"));
  EXPECT_NE(CandidateSeed(1, "r/g0/i1/e1/c0003"), CandidateSeed(1, "r/g0/i1/e1/c0004"));
  EXPECT_NE(CandidateSeed(1, "r/g0/i1/e1/c0003"), CandidateSeed(2, "r/g0/i1/e1/c0003"));
}

TEST(TrainerAndGenerator, PretrainPublishLoadAndGenerate) {
  const auto dir = test_support::MakeTempDir("trainer_dds");
  FillArchive(dir, {{"a", 0.2, 1.0, 0.0}, {"b", 0.2, 0.5, -0.5}});
  TrainerOptions t;
  t.run_dir = dir;
  t.run_name = "tt";
  t.generator.model.width = 16;
  t.generator.model.heads = 2;
  t.generator.model.global_layers = 1;
  t.generator.model.local_layers = 1;
  t.generator.history = 4;
  t.generator.horizon = 8;
  t.generator.train.batch = 4;
  t.generator.train.log_every = 1;
  t.generator.diffusion.train_steps = 50;
  t.generator.diffusion.ddim_steps = 2;
  t.generator.sample.max_frames = 30;
  TrainerService trainer({.id = "tt/trainer", .kind = "trainer"}, t);
  trainer.Configure(dds::testing::LoopbackParticipant("trainer"));
  trainer.Activate();
  generator_service::GeneratorServiceOptions g;
  g.run_name = "tt";
  g.work_dir = dir / "received";
  g.batch = 2;
  generator_service::GeneratorService gen({.id = "tt/generator", .kind = "generator"}, g);
  gen.Configure(dds::testing::LoopbackParticipant("generator"));
  gen.Activate();

  auto side = dds::testing::LoopbackParticipant("orchestrator");
  Received<dart::msg::ModelUpdatePubSubType> models(side, dds::topics::kModels,
                                                    dds::TopicClass::kModels);
  Received<dart::msg::EvalJobPubSubType> candidates(side, dds::topics::kCandidates,
                                                    dds::TopicClass::kWork);
  dds::Publisher<dart::msg::TrainRequestPubSubType> requests(side, dds::topics::kTrainRequests,
                                                             dds::TopicClass::kGoals);
  dds::Publisher<dart::msg::GoalBatchPubSubType> goals(side, dds::topics::kGoals,
                                                       dds::TopicClass::kGoals);
  ASSERT_TRUE(requests.WaitForReaders(1, seconds(10)));
  ASSERT_TRUE(goals.WaitForReaders(1, seconds(10)));

  dart::msg::TrainRequest r;
  r.request_id(7);
  r.run_name("tt");
  r.task("pick_place");
  r.kind(dart::msg::ModelKind::MODEL_GENERATOR);
  r.fresh(true);
  r.steps(3);
  requests.Write(r);
  ASSERT_TRUE(WaitUntil([&] { return !models.Samples().empty(); }));
  const dart::msg::ModelUpdate u = models.Samples().back();
  EXPECT_EQ(u.error(), "");
  EXPECT_EQ(u.request_id(), 7u);
  EXPECT_EQ(u.version(), 1u);
  EXPECT_EQ(u.format(), "dart-generator");
  EXPECT_EQ(wire::Sha256Hex(u.bytes()), u.sha256().to_string());
  EXPECT_EQ(wire::ReadFileBytes(dir / "checkpoints" / "generator_v1.pt"), u.bytes());
  EXPECT_NE(u.note().find("2 rollouts of 2 elites in 2 bins"), std::string::npos) << u.note();
  ASSERT_TRUE(WaitUntil([&] { return gen.model_version() == 1; }));

  // The tracker step is answered as skipped.
  r.request_id(8);
  r.kind(dart::msg::ModelKind::MODEL_TRACKER);
  requests.Write(r);
  ASSERT_TRUE(WaitUntil([&] {
    const auto all = models.Samples();
    return all.size() >= 2 && all.back().request_id() == 8;
  }));
  const dart::msg::ModelUpdate skipped = models.Samples().back();
  EXPECT_EQ(skipped.version(), 0u);
  EXPECT_NE(skipped.note().find("tracker training skipped"), std::string::npos);

  dart::msg::GoalBatch b;
  b.batch_id(9);
  b.run_name("tt");
  b.task("pick_place");
  b.job_prefix("tt/g0/i0/e1");
  b.generator_version(1);
  for (int i = 0; i < 3; ++i) {
    dart::msg::Goal goal;
    goal.goal({0.8 + 0.1 * i, -0.2});
    goal.zone(dart::msg::GoalZone::ZONE_EXPLORE);
    b.goals().push_back(goal);
  }
  goals.Write(b);
  ASSERT_TRUE(WaitUntil([&] { return candidates.Samples().size() >= 3; }));
  std::set<std::string> ids;
  for (const auto& c : candidates.Samples()) {
    ids.insert(c.job_id().to_string());
    EXPECT_EQ(c.worker_id(), "");
    EXPECT_EQ(c.generator_version(), 1u);
    EXPECT_EQ(c.source(), dart::msg::ClipSource::SOURCE_GENERATED);
    const motion::Clip clip = wire::FromMessage(c.clip(), c.job_id().to_string());
    EXPECT_GE(clip.frames(), 5);
    EXPECT_LE(clip.frames(), 30);
    EXPECT_TRUE(clip.has_object());
  }
  EXPECT_EQ(ids,
            (std::set<std::string>{"tt/g0/i0/e1/c0000", "tt/g0/i0/e1/c0001", "tt/g0/i0/e1/c0002"}));
}

// Algorithm 1, line 16 with the policy tracker: the trainer runs DAgger from wbc on the archive's
// rollouts, warm started from the run's policy, saves checkpoints/policy_v1.npz and publishes it;
// an evaluator service receives it and tracks a job naming version 1 with it (the result equals
// a direct evaluation with that file, not the one with the starting policy); a version that
// never comes is an error result.
TEST(TrainerAndEvaluator, ThePolicyIsRetrainedPublishedAndTrackedWith) {
  const auto dir = test_support::MakeTempDir("trainer_policy");
  FillArchive(dir, {{"a", 0.2, 1.0, 0.0}, {"b", 0.2, 0.5, -0.5}});
  const fs::path start = dir / "start.npz";
  policy::MlpPolicy::Init(policy::ObservationSet::kNoStateEstimation, {32, 32},
                          sim::Scene().joints(), 1)
      .Save(start);
  TrainerOptions t;
  t.run_dir = dir;
  t.run_name = "tp";
  t.tracker = "policy";
  t.tracker_config = "checkpoint: " + start.string() + "\n";
  t.dagger.rounds = 1;
  t.dagger.episodes = 2;
  t.dagger.max_episode_frames = 20;
  t.dagger.epochs = 2;
  t.dagger.batch = 32;
  t.dagger.threads = 1;
  TrainerService trainer({.id = "tp/trainer", .kind = "trainer"}, t);
  trainer.Configure(dds::testing::LoopbackParticipant("trainer"));
  trainer.Activate();
  evaluator::EvaluatorOptions e;
  e.workers = 1;
  e.model_wait_s = 2;
  evaluator::EvaluatorService eval({.id = "tp/evaluator-0", .kind = "evaluator"}, e);
  eval.Configure(dds::testing::LoopbackParticipant("evaluator"));
  eval.Activate();

  auto side = dds::testing::LoopbackParticipant("orchestrator");
  Received<dart::msg::ModelUpdatePubSubType> models(side, dds::topics::kModels,
                                                    dds::TopicClass::kModels);
  Received<dart::msg::EvalResultPubSubType> results(side, dds::topics::kEvalResults,
                                                    dds::TopicClass::kWork);
  dds::Publisher<dart::msg::TrainRequestPubSubType> requests(side, dds::topics::kTrainRequests,
                                                             dds::TopicClass::kGoals);
  dds::Publisher<dart::msg::EvalJobPubSubType> jobs(side, dds::topics::kEvalJobs,
                                                    dds::TopicClass::kWork);
  ASSERT_TRUE(requests.WaitForReaders(1, seconds(10)));
  ASSERT_TRUE(jobs.WaitForReaders(1, seconds(10)));

  dart::msg::TrainRequest r;
  r.request_id(3);
  r.run_name("tp");
  r.task("pick_place");
  r.kind(dart::msg::ModelKind::MODEL_TRACKER);
  r.generation(0);
  requests.Write(r);
  ASSERT_TRUE(WaitUntil([&] { return !models.Samples().empty(); }));
  const dart::msg::ModelUpdate u = models.Samples().back();
  ASSERT_EQ(u.error(), "");
  EXPECT_EQ(u.kind(), dart::msg::ModelKind::MODEL_TRACKER);
  EXPECT_EQ(u.version(), 1u);
  EXPECT_EQ(u.format(), "dart-policy");
  EXPECT_EQ(wire::Sha256Hex(u.bytes()), u.sha256().to_string());
  const fs::path v1 = dir / "checkpoints" / "policy_v1.npz";
  EXPECT_EQ(wire::ReadFileBytes(v1), u.bytes());
  EXPECT_NE(u.note().find("1 DAgger rounds on 2 rollouts of 2 elites in 2 bins, from start.npz"),
            std::string::npos)
      << u.note();
  const policy::MlpPolicy trained = policy::MlpPolicy::Load(v1);
  EXPECT_EQ(trained.stage, "dagger");
  EXPECT_EQ(trained.iterations, 1);
  ASSERT_TRUE(WaitUntil([&] { return eval.Counter("models_loaded") == 1; }));

  dart::msg::EvalJob job;
  job.job_id("tp/g1/i0/e1/c0000");
  job.worker_id("tp/evaluator-0");
  job.run_name("tp");
  job.task("pick_place");
  job.tracker("policy");
  job.tracker_config(t.tracker_config);
  job.tracker_version(1);
  job.tau_f(1e-3);
  job.source(dart::msg::ClipSource::SOURCE_GENERATED);
  job.clip(wire::ToMessage(motion::ReadClip(test_support::DemoNpz())));
  jobs.Write(job);
  dart::msg::EvalJob missing = job;
  missing.job_id("tp/g1/i0/e1/c0001");
  missing.tracker_version(2);
  jobs.Write(missing);
  ASSERT_TRUE(WaitUntil([&] { return results.Samples().size() >= 2; }));
  std::map<std::string, dart::msg::EvalResult> by_id;
  for (const auto& m : results.Samples()) by_id[m.job_id().to_string()] = m;
  const dart::msg::EvalResult& got = by_id.at("tp/g1/i0/e1/c0000");
  EXPECT_EQ(got.error(), "");
  EXPECT_EQ(got.tracker_version(), 1u);
  EXPECT_NE(by_id.at("tp/g1/i0/e1/c0001")
                .error()
                .find("policy version 2 of run tp did not arrive on dart/models within 2 s"),
            std::string::npos)
      << by_id.at("tp/g1/i0/e1/c0001").error();
  evaluator::JobEvaluator direct("", "");
  const dart::msg::EvalResult with_v1 = direct.Evaluate(
      job, "direct", evaluator::TrackerModel{.checkpoint = v1.string(), .error = ""});
  job.tracker_version(0);
  const dart::msg::EvalResult with_start = direct.Evaluate(job, "direct");
  std::printf("tracked %.2f s, fitness %.4g with version 1; %.2f s, %.4g with the start\n",
              with_v1.tracked_duration_s(), with_v1.fitness(), with_start.tracked_duration_s(),
              with_start.fitness());
  EXPECT_EQ(got.tracked_duration_s(), with_v1.tracked_duration_s());
  EXPECT_EQ(got.fitness(), with_v1.fitness());
  EXPECT_NE(got.tracked_duration_s(), with_start.tracked_duration_s());
  eval.Shutdown();
  trainer.Shutdown();
}

}  // namespace
}  // namespace dart::trainer
