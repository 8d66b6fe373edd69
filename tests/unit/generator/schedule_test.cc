// The training and sampling options issue 16 added: the learning-rate schedule, left-right
// mirroring of the training clips, the sampler's stopping rule at the set-down, and configs/
// generator/cpu.yaml.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dart/core/config.h"
#include "dart/generator/allocator.h"
#include "dart/generator/generator.h"
#include "dart/generator/options.h"
#include "dart/motion/clip_io.h"
#include "dart/robot/robot_model.h"
#include "dart/tasks/task_registry.h"
#include "dart/test_support/expect_error.h"
#include "dart/test_support/shared_data.h"

namespace dart::generator {
namespace {

using test_support::ExpectError;

TEST(GeneratorSchedule, WarmupThenCosine) {
  TrainOptions t;
  t.steps = 101;
  t.lr = 1e-3;
  EXPECT_DOUBLE_EQ(ScheduledLr(t, 0), 1e-3);  // constant, no warm-up
  EXPECT_DOUBLE_EQ(ScheduledLr(t, 100), 1e-3);
  t.warmup_steps = 10;
  EXPECT_DOUBLE_EQ(ScheduledLr(t, 0), 1e-4);
  EXPECT_DOUBLE_EQ(ScheduledLr(t, 9), 1e-3);
  t.warmup_steps = 0;
  t.lr_schedule = LrSchedule::kCosine;
  t.lr_final_fraction = 0.1;
  EXPECT_DOUBLE_EQ(ScheduledLr(t, 0), 1e-3);
  EXPECT_NEAR(ScheduledLr(t, 50), 0.55e-3, 1e-15);  // half way: the mean of lr and lr_final
  EXPECT_NEAR(ScheduledLr(t, 100), 1e-4, 1e-15);
  for (int s = 1; s <= 100; ++s) EXPECT_LT(ScheduledLr(t, s), ScheduledLr(t, s - 1));
}

// A box on the floor pushed 1 m in x at 1 m/s (frames 10-60), then still.
motion::Clip SlidingBox(int frames, double lift) {
  motion::Clip c;
  c.fps = 50;
  c.root_pos = motion::RowMatrix::Zero(frames, 3);
  c.root_quat = motion::RowMatrix::Zero(frames, 4);
  c.root_quat.col(0).setOnes();
  c.joint_pos = motion::RowMatrix::Zero(frames, 29);
  c.object_pos = motion::RowMatrix::Zero(frames, 3);
  c.object_quat = motion::RowMatrix::Zero(frames, 4);
  c.object_quat.col(0).setOnes();
  for (int t = 0; t < frames; ++t) {
    c.object_pos(t, 0) = 0.02 * std::clamp(t - 10, 0, 50);
    c.object_pos(t, 2) = 0.15 + (t > 30 ? lift : 0.0);
  }
  return c;
}

TEST(GeneratorStopRule, TheClipEndsAtTheEndOfTheSetDown) {
  SampleOptions s;  // rest_motion 0.3 m, rest_speed 0.1 m/s, rest_time 0.5 s, on the floor
  // Still from frame 61 on; 25 still frames (0.5 s) end at frame 85: 86 frames.
  EXPECT_EQ(ObjectRestEnd(SlidingBox(200, 0.0), s), 86);
  EXPECT_EQ(ObjectRestEnd(SlidingBox(85, 0.0), s), 0);  // not yet rested long enough
  // The box still before it moved is not a set-down.
  EXPECT_EQ(ObjectRestEnd(SlidingBox(40, 0.0), s), 0);
  // Held 0.5 m up: not on the floor, no rest, unless the rule ignores the height (hand-off).
  EXPECT_EQ(ObjectRestEnd(SlidingBox(200, 0.5), s), 0);
  s.rest_on_floor = false;
  EXPECT_EQ(ObjectRestEnd(SlidingBox(200, 0.5), s), 86);

  // The shared demo: its box is set down at the end of the clip and rests there.
  const motion::Clip demo = motion::ReadClip(test_support::DemoNpz());
  const int end = ObjectRestEnd(demo, SampleOptions{});
  std::printf("measured demo rest end: frame %d of %d\n", end, demo.frames());
  EXPECT_GT(end, 0);
  EXPECT_LE(end, demo.frames());
  // By then the box is within 3 cm of its start height and within 5 cm of its final place.
  EXPECT_LT(std::abs(demo.ObjectPos(end - 1).z() - demo.ObjectPos(0).z()), 0.03);
  EXPECT_LT((demo.ObjectPos(end - 1) - demo.ObjectPos(demo.frames() - 1)).norm(), 0.05);
}

TEST(GeneratorMirror, TrainsOnTwiceTheWindows) {
  const robot::RobotModel model = robot::RobotModel::Load();
  const std::unique_ptr<tasks::Task> task = tasks::LoadTask("pick_place");
  const motion::Clip demo = motion::SliceFrames(motion::ReadClip(test_support::DemoNpz()), 0, 80);
  GeneratorOptions o;
  o.history = 4;
  o.horizon = 8;
  o.model.width = 32;
  o.model.heads = 2;
  o.model.global_layers = 1;
  o.model.local_layers = 1;
  o.diffusion.train_steps = 100;
  o.train.batch = 4;
  o.train.steps = 2;
  const auto codec = motion::FrameFeatures::FromJointTable(model.joints(), true);
  Generator plain(o, codec, *task);
  const TrainReport a = plain.Train({demo}, *task);
  o.train.mirror = true;
  Generator mirrored(o, codec, *task);
  const TrainReport b = mirrored.Train({demo}, *task);
  EXPECT_EQ(b.windows, 2 * a.windows);
  EXPECT_EQ(mirrored.start_frames().size(), 2u);
}

TEST(GeneratorOptions, CpuProfileAndTheNewKeys) {
  const GeneratorOptions cpu = GeneratorOptions::FromConfig(
      Config::Load(std::string(DART_SOURCE_DIR) + "/configs/generator/cpu.yaml"));
  EXPECT_EQ(cpu.model.width, 128);
  EXPECT_GT(cpu.train.steps, 0);
  EXPECT_DOUBLE_EQ(cpu.sample.smooth_sigma, 3.0);
  EXPECT_TRUE(cpu.remaining_goal);
  EXPECT_TRUE(cpu.train.mirror);
  EXPECT_DOUBLE_EQ(cpu.sample.length_factor, 1.5);
  const GeneratorOptions defaults;
  EXPECT_DOUBLE_EQ(defaults.sample.length_factor, 0.0);
  EXPECT_FALSE(defaults.remaining_goal);
  // The key survives the checkpoint's YAML.
  EXPECT_TRUE(GeneratorOptions::FromConfig(Config::Parse(cpu.ToYaml(), "t")).remaining_goal);
  EXPECT_DOUBLE_EQ(
      GeneratorOptions::FromConfig(Config::Parse(cpu.ToYaml(), "t")).sample.length_factor, 1.5);
  const GeneratorOptions o = GeneratorOptions::FromConfig(Config::Parse(
      "train: {lr_schedule: cosine, warmup_steps: 7, lr_final_fraction: 0.2, mirror: true, "
      "loss_weights: {object_pos: 4, root_xy: 2}}\n"
      "sample: {stop: rest, rest_motion: 0.4, rest_speed: 0.2, rest_time: 1.0, "
      "rest_on_floor: false, smooth_sigma: 2.5, ground: true}",
      "t"));
  EXPECT_EQ(o.train.lr_schedule, LrSchedule::kCosine);
  EXPECT_EQ(o.train.warmup_steps, 7);
  EXPECT_TRUE(o.train.mirror);
  EXPECT_EQ(o.train.loss_weights,
            (std::map<std::string, double>{{"object_pos", 4}, {"root_xy", 2}}));
  EXPECT_TRUE(defaults.train.loss_weights.empty());
  ExpectError(
      [] {
        GeneratorOptions::FromConfig(Config::Parse("train: {loss_weights: {objct_pos: 4}}", "t"));
      },
      {"objct_pos", "object_pos"});
  EXPECT_EQ(o.sample.stop, StopRule::kRest);
  EXPECT_FALSE(o.sample.rest_on_floor);
  EXPECT_DOUBLE_EQ(o.sample.smooth_sigma, 2.5);
  EXPECT_TRUE(o.sample.ground);
  EXPECT_FALSE(defaults.sample.ground);
  // sample.ground on a clip: the lower sole to the floor (the demo hovering 5 cm comes down),
  // nothing when it is off.
  const robot::RobotModel robot = robot::RobotModel::Load();
  motion::Clip hover = motion::ReadClip(test_support::DemoNpz());
  hover.root_pos.col(2).array() += 0.05;
  motion::Clip off = hover, on = hover;
  GroundGenerated(defaults.sample, robot.model(), off);
  EXPECT_EQ(off.root_pos, hover.root_pos);
  GroundGenerated(o.sample, robot.model(), on);
  EXPECT_EQ(on.metadata.at("generator_ground"), "1");
  EXPECT_NEAR(on.root_pos(0, 2), hover.root_pos(0, 2) - 0.05, 0.006);  // the demo: +-5 mm
  const GeneratorOptions back = GeneratorOptions::FromConfig(Config::Parse(o.ToYaml(), "yaml"));
  EXPECT_EQ(back.ToYaml(), o.ToYaml());
  ExpectError([] { GeneratorOptions::FromConfig(Config::Parse("sample: {stop: never}", "t")); },
              {"stop", "never"});
  ExpectError(
      [] { GeneratorOptions::FromConfig(Config::Parse("train: {lr_schedule: linear}", "t")); },
      {"lr_schedule"});
}

TEST(GeneratorAllocator, KeepsFreedMemoryInTheProcess) {
  const std::string applied = TuneMallocForTensors();
  std::printf("measured malloc settings applied: '%s'\n", applied.c_str());
#if defined(__GLIBC__)
  if (std::getenv("MALLOC_TRIM_THRESHOLD_") == nullptr) {
    EXPECT_NE(applied.find("trim_threshold=1073741824"), std::string::npos) << applied;
  }
  if (std::getenv("MALLOC_TOP_PAD_") == nullptr) {
    EXPECT_NE(applied.find("top_pad=268435456"), std::string::npos) << applied;
  }
#endif
  EXPECT_EQ(TuneMallocForTensors(), applied);  // once per process
}

}  // namespace
}  // namespace dart::generator
