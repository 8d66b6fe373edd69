// The generator on the shared pick-and-place demo: network shapes, an overfit run, DDIM
// determinism, exact history inpainting, guidance weight 0 = the unconditional model, the
// checkpoint round trip, stitched generation and the cross-attention map. Tiny models, few steps.
#include "dart/generator/generator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <utility>

#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"

namespace dart::generator {
namespace {

using test_support::ExpectError;

// A temporary folder removed when the test ends.
class ScopedDir {
 public:
  explicit ScopedDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("dart_generator_" + std::to_string(getpid()) + "_" + name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScopedDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

GeneratorOptions TinyOptions(Architecture arch = Architecture::kDual) {
  GeneratorOptions o;
  o.history = 4;
  o.horizon = 8;
  o.model.architecture = arch;
  o.model.width = 32;
  o.model.heads = 2;
  o.model.global_layers = 1;
  o.model.local_layers = 1;
  o.model.flat_layers = 2;
  o.model.mlp_ratio = 2.0;
  o.diffusion.train_steps = 100;
  o.diffusion.guidance = 1.5;
  o.train.batch = 16;
  o.train.lr = 2e-3;
  o.train.ema = 0.9;
  o.train.window_stride = 4;
  o.train.log_every = 25;
  o.sample.max_frames = 41;
  return o;
}

const motion::Clip& Demo() {
  static const motion::Clip demo = motion::ReadClip(test_support::DemoNpz());
  return demo;
}
const tasks::Task& PickPlace() {
  static const std::unique_ptr<tasks::Task> task = tasks::LoadTask("pick_place");
  return *task;
}
motion::FrameFeatures Codec(bool with_object = true) {
  static const robot::RobotModel model = robot::RobotModel::Load();
  return motion::FrameFeatures::FromJointTable(model.joints(), with_object);
}
// The first `frames` frames of the demo (the reach towards the box).
motion::Clip DemoPart(int frames) { return motion::SliceFrames(Demo(), 0, frames); }

// The future rows' RMS error in normalised units.
double NormalisedError(const Generator& gen, const motion::RowMatrix& a,
                       const motion::RowMatrix& b) {
  const int h = gen.options().history;
  const Eigen::ArrayXXd d = (a.bottomRows(a.rows() - h) - b.bottomRows(b.rows() - h)).array();
  const Eigen::ArrayXd s = gen.feature_std().array();
  double sum = 0.0;
  for (int r = 0; r < d.rows(); ++r) sum += (d.row(r).transpose() / s).square().sum();
  return std::sqrt(sum / static_cast<double>(d.size()));
}

// One generator trained briefly, shared by the sampling tests.
class TrainedGenerator : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    GeneratorOptions o = TinyOptions();
    o.train.steps = 150;
    gen_ = new Generator(o, Codec(), PickPlace());
    gen_->Train({DemoPart(120)}, PickPlace());
    window_ = motion::SegmentClip(DemoPart(120), gen_->codec(), o.TrainWindows())[5];
    cond_ = WindowCondition(PickPlace(), PickPlace().AchievedGoal(DemoPart(120)), DemoPart(120),
                            window_.anchor_frame);
  }
  static void TearDownTestSuite() {
    delete gen_;
    gen_ = nullptr;
  }
  static motion::RowMatrix History() { return window_.features.topRows(gen_->options().history); }

  static Generator* gen_;
  static motion::Window window_;
  static Eigen::VectorXd cond_;
};
Generator* TrainedGenerator::gen_ = nullptr;
motion::Window TrainedGenerator::window_;
Eigen::VectorXd TrainedGenerator::cond_;

TEST(Generator, DenoiserShapesForBothArchitectures) {
  for (Architecture arch : {Architecture::kDual, Architecture::kFlat}) {
    for (bool with_object : {true, false}) {
      const std::unique_ptr<tasks::Task> task =
          tasks::LoadTask(with_object ? "pick_place" : "none");
      const Generator gen(TinyOptions(arch), Codec(with_object), *task);
      const int rows = 12, dim = with_object ? 48 : 39, groups = with_object ? 7 : 5;
      const Eigen::MatrixXf x = Eigen::MatrixXf::Random(rows, dim);
      Eigen::MatrixXi level = Eigen::MatrixXi::Constant(rows, groups, 60);
      level.topRows(4).setZero();
      const Eigen::VectorXd cond = Eigen::VectorXd::Zero(2 * task->dims() + 4);
      const Eigen::MatrixXf out = gen.Denoise(x, level, cond, false, false);
      EXPECT_EQ(out.rows(), rows);
      EXPECT_EQ(out.cols(), dim);
      EXPECT_TRUE(out.allFinite());
      EXPECT_GT(gen.parameter_count(), 1000);
      ExpectError([&] { gen.Denoise(x.topRows(5), level, cond, false, false); }, {"Denoise"});
      ExpectError([&] { gen.Denoise(x, level, Eigen::VectorXd::Zero(3), false, false); },
                  {"condition has 3"});
      const motion::RowMatrix hist = motion::RowMatrix::Zero(4, dim);
      EXPECT_EQ(gen.SampleWindow(hist, cond, 1).rows(), rows);
      ExpectError([&] { gen.SampleWindow(motion::RowMatrix::Zero(3, dim), cond, 1); },
                  {"history must be [4"});
    }
  }
  // The codec must match the task's box.
  ExpectError([] { Generator gen(TinyOptions(), Codec(false), PickPlace()); }, {"box"});
}

TEST(Generator, OverfitsOneClipAndSamplesNearIt) {
  GeneratorOptions o = TinyOptions();
  o.train.steps = 600;
  o.train.window_stride = 8;
  o.diffusion.goal_drop_prob = 0.0;
  const motion::Clip clip = DemoPart(80);
  Generator gen(o, Codec(), PickPlace());
  const std::vector<motion::Window> windows =
      motion::SegmentClip(clip, gen.codec(), o.TrainWindows());
  const Eigen::VectorXd goal = PickPlace().AchievedGoal(clip);
  const TrainReport report = gen.Train({clip}, PickPlace());
  std::printf("overfit: %d windows, %d steps, loss %.4f -> %.4f (x%.1f) in %.1f s, %.0f tokens/s\n",
              report.windows, o.train.steps, report.first_loss, report.last_loss,
              report.first_loss / report.last_loss, report.seconds,
              static_cast<double>(report.tokens) / report.seconds);
  EXPECT_GT(report.first_loss / report.last_loss, 5.0);
  // A sample from a training window's history and condition lands on that window's future;
  // the baseline is the dataset mean (what an untrained, zero-initialised model predicts).
  double worst = 0.0, mean = 0.0, baseline = 0.0;
  for (int k : {1, 4, 7}) {
    const motion::Window& w = windows[k];
    const Eigen::VectorXd cond = WindowCondition(PickPlace(), goal, clip, w.anchor_frame);
    const motion::RowMatrix s = gen.SampleWindow(w.features.topRows(o.history), cond, 11 + k);
    const double err = NormalisedError(gen, s, w.features);
    motion::RowMatrix avg = w.features;
    avg.rowwise() = gen.feature_mean().transpose();
    baseline += NormalisedError(gen, avg, w.features) / 3;
    worst = std::max(worst, err);
    mean += err / 3;
  }
  std::printf(
      "overfit: sample vs training window, normalised RMS error mean %.3f worst %.3f "
      "(dataset mean: %.3f)\n",
      mean, worst, baseline);
  EXPECT_LT(worst, 0.2);
  EXPECT_LT(worst, 0.25 * baseline);
}

TEST_F(TrainedGenerator, DdimIsDeterministicForASeed) {
  const motion::RowMatrix a = gen_->SampleWindow(History(), cond_, 42);
  const motion::RowMatrix b = gen_->SampleWindow(History(), cond_, 42);
  const motion::RowMatrix c = gen_->SampleWindow(History(), cond_, 43);
  EXPECT_EQ(a, b);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 1e-4);
}

TEST_F(TrainedGenerator, InpaintedHistoryEqualsTheGivenHistory) {
  const motion::RowMatrix hist = History();
  for (uint64_t seed : {1u, 2u, 3u}) {
    const motion::RowMatrix s = gen_->SampleWindow(hist, cond_, seed);
    EXPECT_EQ(s.topRows(hist.rows()), hist);  // exactly, not approximately
    EXPECT_TRUE(s.allFinite());
  }
}

TEST_F(TrainedGenerator, GuidanceZeroIsTheUnconditionalModel) {
  const motion::RowMatrix w0 = gen_->SampleWindow(History(), cond_, 5, 0.0);
  const motion::RowMatrix u = gen_->SampleWindow(History(), cond_, 5, 1.0, /*unconditional=*/true);
  EXPECT_LT((w0 - u).cwiseAbs().maxCoeff(), 1e-5);
  // and the goal matters once guided
  const motion::RowMatrix w3 = gen_->SampleWindow(History(), cond_, 5, 3.0);
  EXPECT_GT((w3 - u).cwiseAbs().maxCoeff(), 1e-4);
}

TEST_F(TrainedGenerator, CheckpointRoundTripReproducesSamples) {
  const ScopedDir dir("ckpt");
  const auto path = dir.path() / "gen.pt";
  gen_->Save(path);
  const Generator back = Generator::Load(path);
  EXPECT_EQ(back.options().ToYaml(), gen_->options().ToYaml());
  EXPECT_EQ(back.trained_steps(), gen_->trained_steps());
  EXPECT_EQ(back.longest_training_clip(), 120);
  EXPECT_EQ(back.task_name(), "pick_place");
  EXPECT_EQ(back.feature_mean(), gen_->feature_mean());
  EXPECT_EQ(back.codec().default_q(), gen_->codec().default_q());
  ASSERT_EQ(back.start_frames().size(), 1u);
  EXPECT_EQ(back.start_frames()[0].root_pos, gen_->start_frames()[0].root_pos);
  EXPECT_EQ(back.SampleWindow(History(), cond_, 9), gen_->SampleWindow(History(), cond_, 9));
  const Eigen::VectorXd goal(Eigen::Vector2d(0.3, -0.2));
  EXPECT_EQ(back.Generate(PickPlace(), goal, DemoPart(1), 4).root_pos,
            gen_->Generate(PickPlace(), goal, DemoPart(1), 4).root_pos);
  ExpectError([&] { Generator::Load(dir.path() / "missing.pt"); }, {"does not exist"});
  {
    std::FILE* f = std::fopen((dir.path() / "junk.pt").c_str(), "w");
    std::fputs("not a checkpoint", f);
    std::fclose(f);
  }
  ExpectError([&] { Generator::Load(dir.path() / "junk.pt"); }, {"not a generator checkpoint"});
}

TEST_F(TrainedGenerator, GeneratesAStitchedClipFromAStartFrame) {
  const Eigen::VectorXd goal(Eigen::Vector2d(0.5, 0.0));
  motion::Clip clip = gen_->Generate(PickPlace(), goal, DemoPart(1), 3);
  // 1 start frame + whole segments of 8 until the 41-frame limit.
  EXPECT_EQ(clip.frames(), 41);
  EXPECT_EQ(clip.root_pos.row(0), Demo().root_pos.row(0));
  EXPECT_EQ(clip.joint_pos.row(0), Demo().joint_pos.row(0));
  ASSERT_TRUE(clip.has_object());
  EXPECT_EQ(clip.metadata.at("task"), "pick_place");
  EXPECT_EQ(clip.metadata.at("generator_segments"), "5");
  EXPECT_NO_THROW(motion::ValidateClip(clip, "generated"));
  double max_step = 0.0;
  for (int t = 1; t < clip.frames(); ++t) {
    max_step = std::max(max_step, (clip.RootPos(t) - clip.RootPos(t - 1)).norm());
  }
  std::printf("generated: %d frames, largest root step %.3f m/frame\n", clip.frames(), max_step);
  EXPECT_LT(max_step, 0.2);
  const ScopedDir dir("gen");
  motion::WriteClipNpz(clip, dir.path() / "g.npz");
  const motion::Clip back = motion::ReadClip(dir.path() / "g.npz");
  EXPECT_EQ(back.frames(), clip.frames());
  EXPECT_TRUE(back.has_object());
  // A start clip of at least h frames is continued.
  const motion::Clip cont = gen_->Generate(PickPlace(), goal, DemoPart(6), 3);
  EXPECT_EQ(cont.root_pos.topRows(6), DemoPart(6).root_pos);
  // sample.length_factor: the clip ends at that share of the longest training clip (120 frames)
  // where that is below max_frames: 0.25 x 120 = 30 (the last segment cut short); 1.0: 41.
  const SampleOptions before = gen_->options().sample;
  SampleOptions relative = before;
  relative.length_factor = 0.25;
  gen_->SetSampleOptions(relative);
  EXPECT_EQ(gen_->FrameLimit(), 30);
  EXPECT_EQ(gen_->Generate(PickPlace(), goal, DemoPart(1), 3).frames(), 30);
  relative.length_factor = 1.0;
  gen_->SetSampleOptions(relative);
  EXPECT_EQ(gen_->Generate(PickPlace(), goal, DemoPart(1), 3).frames(), 41);
  gen_->SetSampleOptions(before);
  ExpectError([&] { gen_->Generate(PickPlace(), Eigen::VectorXd::Zero(3), DemoPart(1), 1); },
              {"goal dims"});
}

TEST_F(TrainedGenerator, BatchedSamplingMatchesOneWindowAtATime) {
  // Three candidates in one DDIM run: each equals its own single run (up to the rounding of
  // batched float products), keeps its history exactly, and differs from the others.
  Eigen::VectorXd other = cond_;
  other.head(2) += Eigen::Vector2d(0.4, -0.3);  // another goal
  const std::vector<motion::RowMatrix> hists(3, History());
  const std::vector<Eigen::VectorXd> conds = {cond_, other, cond_};
  const std::vector<uint64_t> seeds = {5, 6, 7};
  const std::vector<motion::RowMatrix> batch = gen_->SampleWindows(hists, conds, seeds);
  ASSERT_EQ(batch.size(), 3u);
  for (size_t b = 0; b < batch.size(); ++b) {
    const motion::RowMatrix single = gen_->SampleWindow(hists[b], conds[b], seeds[b]);
    EXPECT_LT((batch[b] - single).cwiseAbs().maxCoeff(), 1e-4) << "window " << b;
    EXPECT_EQ(batch[b].topRows(History().rows()), History());
  }
  EXPECT_GT((batch[0] - batch[2]).cwiseAbs().maxCoeff(), 1e-3);  // seeds differ
  EXPECT_GT((batch[0] - batch[1]).cwiseAbs().maxCoeff(), 1e-3);  // goals differ
  EXPECT_TRUE(gen_->SampleWindows({}, {}, {}).empty());
  // Split into runs of two windows (sample.max_batch): the same samples.
  const SampleOptions before = gen_->options().sample;
  SampleOptions runs_of_two = before;
  runs_of_two.max_batch = 2;
  gen_->SetSampleOptions(runs_of_two);
  const std::vector<motion::RowMatrix> split = gen_->SampleWindows(hists, conds, seeds);
  gen_->SetSampleOptions(before);
  ASSERT_EQ(split.size(), 3u);
  for (size_t b = 0; b < split.size(); ++b) {
    EXPECT_LT((split[b] - batch[b]).cwiseAbs().maxCoeff(), 1e-4) << "window " << b;
  }
  // The sampling-time diffusion keys: the guidance of SetSamplingOptions is the one an explicit
  // `guidance` argument gives, fewer DDIM steps give another sample, and the steps stay within
  // the trained noise levels.
  {
    const GeneratorOptions saved = gen_->options();
    GeneratorOptions o = saved;
    o.diffusion.guidance = 0.5;
    gen_->SetSamplingOptions(o);
    EXPECT_DOUBLE_EQ(gen_->options().diffusion.guidance, 0.5);
    const motion::RowMatrix half = gen_->SampleWindow(hists[0], conds[0], seeds[0]);
    const motion::RowMatrix explicit_half = gen_->SampleWindow(hists[0], conds[0], seeds[0], 0.5);
    EXPECT_LT((half - explicit_half).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_GT((half - batch[0]).cwiseAbs().maxCoeff(), 1e-3);
    o.diffusion.guidance = saved.diffusion.guidance;
    o.diffusion.ddim_steps = 3;
    gen_->SetSamplingOptions(o);
    EXPECT_GT((gen_->SampleWindow(hists[0], conds[0], seeds[0]) - batch[0]).cwiseAbs().maxCoeff(),
              1e-3);
    o.diffusion.ddim_steps = o.diffusion.train_steps + 1;
    ExpectError([&] { gen_->SetSamplingOptions(o); }, {"ddim_steps", "must be <="});
    EXPECT_EQ(gen_->options().diffusion.ddim_steps, 3);  // a rejected change changes nothing
    gen_->SetSamplingOptions(saved);
    EXPECT_TRUE(Generator::IsSamplingOverride("diffusion.guidance=1.5"));
    EXPECT_TRUE(Generator::IsSamplingOverride("sample.max_frames=600"));
    EXPECT_FALSE(Generator::IsSamplingOverride("diffusion.unmask_prob=0"));
    EXPECT_FALSE(Generator::IsSamplingOverride("train.lr=0.1"));
    EXPECT_LT((gen_->SampleWindow(hists[0], conds[0], seeds[0]) - batch[0]).cwiseAbs().maxCoeff(),
              1e-4);
  }
  ExpectError([&] { gen_->SampleWindows(hists, conds, {1, 2}); }, {"one condition and one seed"});
  ExpectError([&] { gen_->SampleWindows({History().topRows(2)}, {cond_}, {1}); },
              {"history must be", "(window 0)"});

  // Whole clips: GenerateBatch stitches every clip as Generate does alone.
  const std::vector<Eigen::VectorXd> goals = {Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(0.2, 0.3)};
  const std::vector<motion::Clip> starts = {DemoPart(1), DemoPart(6)};
  const std::vector<motion::Clip> clips = gen_->GenerateBatch(PickPlace(), goals, starts, {3, 4});
  ASSERT_EQ(clips.size(), 2u);
  for (size_t b = 0; b < clips.size(); ++b) {
    const motion::Clip one = gen_->Generate(PickPlace(), goals[b], starts[b], b == 0 ? 3 : 4);
    ASSERT_EQ(clips[b].frames(), one.frames()) << "clip " << b;
    EXPECT_LT((clips[b].root_pos - one.root_pos).cwiseAbs().maxCoeff(), 1e-3) << "clip " << b;
    EXPECT_LT((clips[b].joint_pos - one.joint_pos).cwiseAbs().maxCoeff(), 1e-3) << "clip " << b;
    EXPECT_EQ(clips[b].metadata.at("generator_seed"), b == 0 ? "3" : "4");
  }
  ExpectError(
      [&] {
        gen_->GenerateBatch(PickPlace(), goals, {DemoPart(1)}, {3, 4});
      },
      {"one start clip and one seed per goal"});
}

TEST_F(TrainedGenerator, CrossAttentionRowsAreDistributions) {
  const Eigen::MatrixXd a = gen_->GroupCrossAttention(window_.features, cond_);
  ASSERT_EQ(a.rows(), 2);  // joints, root_tilt6d
  ASSERT_EQ(a.cols(), 5);  // root_xy, root_height, root_yaw, object_pos, object_rot6d
  for (int r = 0; r < a.rows(); ++r) EXPECT_NEAR(a.row(r).sum(), 1.0, 1e-5);
  EXPECT_GE(a.minCoeff(), 0.0);
}

// window.remaining_goal: the goal minus what is achieved, in the anchor's heading frame, derived
// here from the box's world positions instead of the task metric.
TEST(Generator, RemainingGoalIsWhatIsLeftInTheAnchorHeadingFrame) {
  const motion::Clip& demo = Demo();
  const int anchor = 200;
  const double yaw0 = tasks::Yaw(demo.RootQuat(0));
  const double yaw = tasks::Yaw(demo.RootQuat(anchor));
  std::printf("demo heading %.3f -> %.3f rad at frame %d\n", yaw0, yaw, anchor);
  ASSERT_GT(std::abs(yaw - yaw0), 0.05);  // the check must see a rotation
  const Eigen::Vector2d box0 = demo.ObjectPos(0).head<2>(), box = demo.ObjectPos(anchor).head<2>();
  const Eigen::Vector2d goal(1.5, -0.5);

  // pick_place: the goal is a displacement in the start heading frame.
  const Eigen::Vector2d target = box0 + Eigen::Rotation2Dd(yaw0) * goal;
  const Eigen::Vector2d expected = Eigen::Rotation2Dd(-yaw) * (target - box);
  const Eigen::VectorXd plain = WindowCondition(PickPlace(), goal, demo, anchor);
  const Eigen::VectorXd with = WindowCondition(PickPlace(), goal, demo, anchor, true);
  ASSERT_EQ(plain.size(), 8);
  ASSERT_EQ(with.size(), 10);
  EXPECT_TRUE(with.head(8).isApprox(plain));
  EXPECT_NEAR(with(8), expected.x(), 1e-9);
  EXPECT_NEAR(with(9), expected.y(), 1e-9);
  // At the first frame nothing is achieved and the heading is the start's: the goal itself.
  EXPECT_TRUE(WindowCondition(PickPlace(), goal, demo, 0, true).tail<2>().isApprox(goal, 1e-9));

  // push: the goal is where the box ends, in the world.
  const std::unique_ptr<tasks::Task> push = tasks::LoadTask("push");
  const Eigen::VectorXd p = WindowCondition(*push, goal, demo, anchor, true);
  const Eigen::Vector2d world_expected = Eigen::Rotation2Dd(-yaw) * (goal - box);
  EXPECT_NEAR(p(8), world_expected.x(), 1e-9);
  EXPECT_NEAR(p(9), world_expected.y(), 1e-9);

  // hand-off: not a planar goal, zeros.
  const std::unique_ptr<tasks::Task> handoff = tasks::LoadTask("handoff");
  const Eigen::VectorXd h =
      WindowCondition(*handoff, Eigen::Vector2d(1.0, 0.4), demo, anchor, true);
  EXPECT_EQ(h.tail<2>(), Eigen::Vector2d::Zero());

  // A generator with the option takes the longer condition and refuses the shorter one.
  GeneratorOptions o = TinyOptions();
  o.remaining_goal = true;
  o.train.steps = 20;
  Generator gen(o, Codec(), PickPlace());
  gen.Train({DemoPart(80)}, PickPlace());
  const motion::Window w = motion::SegmentClip(DemoPart(80), gen.codec(), o.TrainWindows())[3];
  const motion::RowMatrix hist = w.features.topRows(o.history);
  const Eigen::VectorXd c = WindowCondition(PickPlace(), goal, DemoPart(80), w.anchor_frame, true);
  EXPECT_EQ(gen.SampleWindow(hist, c, 1).rows(), o.history + o.horizon);
  ExpectError([&] { gen.SampleWindow(hist, c.head(8), 1); }, {"window.remaining_goal"});
  EXPECT_GT(gen.Generate(PickPlace(), goal, DemoPart(1), 1).frames(), 1);
}

TEST(Generator, TrainingAndSamplingInShardsMatchOneThread) {
  // The batch in 3 shards on 3 threads (each with single-threaded BLAS, the gradients summed in
  // shard order) trains the same model as one thread, up to float rounding, and samples the
  // same windows; the same thread count twice gives identical results.
  const auto train = [](int threads) {
    GeneratorOptions o = TinyOptions();
    o.train.steps = 30;
    o.train.log_every = 10;
    o.threads = threads;
    auto gen = std::make_unique<Generator>(o, Codec(), PickPlace());
    const TrainReport r = gen->Train({DemoPart(80)}, PickPlace());
    return std::make_pair(std::move(gen), r.losses);
  };
  const auto [one, one_losses] = train(1);
  const auto [three, three_losses] = train(3);
  const auto [again, again_losses] = train(3);
  ASSERT_EQ(one_losses.size(), 3u);
  ASSERT_EQ(three_losses.size(), one_losses.size());
  for (size_t i = 0; i < one_losses.size(); ++i) {
    std::printf("loss at step %zu: 1 thread %.7f, 3 threads %.7f (relative difference %.1e)\n",
                10 * (i + 1), one_losses[i], three_losses[i],
                std::abs(three_losses[i] / one_losses[i] - 1.0));
    EXPECT_NEAR(three_losses[i], one_losses[i], 1e-6 * one_losses[i])  // measured 4e-8
        << "log point " << i;
    EXPECT_EQ(again_losses[i], three_losses[i]);
  }
  const motion::Window w =
      motion::SegmentClip(DemoPart(80), one->codec(), one->options().TrainWindows())[3];
  const motion::RowMatrix hist = w.features.topRows(one->options().history);
  const Eigen::VectorXd c = WindowCondition(PickPlace(), PickPlace().AchievedGoal(DemoPart(80)),
                                            DemoPart(80), w.anchor_frame);
  const std::vector<motion::RowMatrix> hists(5, hist);
  const std::vector<Eigen::VectorXd> conds(5, c);
  const std::vector<uint64_t> seeds = {1, 2, 3, 4, 5};
  const std::vector<motion::RowMatrix> by_one = one->SampleWindows(hists, conds, seeds);
  const std::vector<motion::RowMatrix> by_three = three->SampleWindows(hists, conds, seeds);
  GeneratorOptions sampling = one->options();
  sampling.threads = 2;  // the same weights sampled in 2 shards
  one->SetSamplingOptions(sampling);
  EXPECT_EQ(one->options().threads, 2);
  const std::vector<motion::RowMatrix> one_by_two = one->SampleWindows(hists, conds, seeds);
  double max_diff = 0.0;
  for (size_t b = 0; b < seeds.size(); ++b) {
    EXPECT_LT((one_by_two[b] - by_one[b]).cwiseAbs().maxCoeff(), 1e-5) << "window " << b;
    max_diff = std::max(max_diff, (by_three[b] - by_one[b]).cwiseAbs().maxCoeff());
  }
  std::printf("largest difference of the samples, 3 threads' model vs 1: %.2e\n", max_diff);
  EXPECT_LT(max_diff, 1e-5);  // measured 6e-7
  EXPECT_TRUE(Generator::IsSamplingOverride("threads=1"));
}

TEST(Generator, FlatVariantTrains) {
  GeneratorOptions o = TinyOptions(Architecture::kFlat);
  o.train.steps = 150;
  Generator gen(o, Codec(), PickPlace());
  const TrainReport r = gen.Train({DemoPart(80)}, PickPlace());
  std::printf("flat: loss %.4f -> %.4f\n", r.first_loss, r.last_loss);
  EXPECT_LT(r.last_loss, 0.5 * r.first_loss);
  ExpectError(
      [&] { gen.GroupCrossAttention(motion::RowMatrix::Zero(12, 48), Eigen::VectorXd::Zero(8)); },
      {"dual"});
}

}  // namespace
}  // namespace dart::generator
