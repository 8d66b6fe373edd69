#include "dart/fitness/fitness_options.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "dart/core/config.h"
#include "dart/robot/robot_model.h"
#include "dart/test_support/temp_dir.h"
#include "fitness_test_util.h"

namespace dart::fitness {
namespace {

using testing::ExpectError;

std::string DefaultYaml() {
  return (std::filesystem::path(DART_SOURCE_DIR) / "configs/fitness/default.yaml").string();
}

TEST(FitnessOptionsTest, DefaultFileHoldsThePapersValues) {
  const FitnessOptions o = FitnessOptions::Load(DefaultYaml());
  EXPECT_EQ(o.sigma_key_body_pos, 0.05);
  EXPECT_EQ(o.sigma_link_vel, 1.0);
  EXPECT_EQ(o.sigma_root_pos, 0.05);
  EXPECT_EQ(o.sigma_root_ori, 0.4);
  EXPECT_EQ(o.sigma_leg_joints, 0.04);
  EXPECT_EQ(o.sigma_object_pose, 1.0);
  EXPECT_EQ(o.object_orientation_weight, 1.0);
  EXPECT_EQ(o.time_aggregation, TimeAggregation::kMeanOfKernels);
  EXPECT_EQ(o.key_body_frame, BodyFrame::kRoot);
  EXPECT_EQ(o.contact_mode, ContactMode::kAllPerFrame);
  EXPECT_EQ(o.contact_threshold, 0.5);
  EXPECT_EQ(o.forward_kinematics, ForwardKinematicsMode::kMissing);
  const auto bodies = o.KeyBodies();
  ASSERT_EQ(bodies.size(), 14u);
  EXPECT_EQ(bodies.front(), "pelvis");
  EXPECT_EQ(bodies[7], "torso_link");

  // The file and the built-in defaults agree.
  const FitnessOptions d;
  EXPECT_EQ(d.sigma_key_body_pos, o.sigma_key_body_pos);
  EXPECT_EQ(d.sigma_leg_joints, o.sigma_leg_joints);
  EXPECT_EQ(d.contact_mode, o.contact_mode);
  EXPECT_EQ(d.tau_f, o.tau_f);
  EXPECT_EQ(o.tau_f, 0.001);  // docs/archive.md, "Choosing tau_f"
  EXPECT_TRUE(o.tau_f_tasks.empty());
}

TEST(FitnessOptionsTest, ReadsEveryKey) {
  const Config cfg = Config::Parse(R"(
sigma: {key_body_pos: 0.1, link_vel: 2, root_pos: 0.2, root_ori: 0.5, leg_joints: 0.06, object_pose: 0.5}
object_orientation_weight: 0.3
time_aggregation: kernel_of_mean
key_body_frame: world
forward_kinematics: always
key_bodies: [pelvis, torso_link]
contact: {mode: per_contact, threshold: 0.25}
)",
                                   "<test>");
  const FitnessOptions o = FitnessOptions::FromConfig(cfg);
  cfg.CheckNoUnknownKeys();
  EXPECT_EQ(o.sigma_key_body_pos, 0.1);
  EXPECT_EQ(o.sigma_link_vel, 2.0);
  EXPECT_EQ(o.sigma_root_pos, 0.2);
  EXPECT_EQ(o.sigma_root_ori, 0.5);
  EXPECT_EQ(o.sigma_leg_joints, 0.06);
  EXPECT_EQ(o.sigma_object_pose, 0.5);
  EXPECT_EQ(o.object_orientation_weight, 0.3);
  EXPECT_EQ(o.time_aggregation, TimeAggregation::kKernelOfMean);
  EXPECT_EQ(o.key_body_frame, BodyFrame::kWorld);
  EXPECT_EQ(o.forward_kinematics, ForwardKinematicsMode::kAlways);
  EXPECT_EQ(o.KeyBodies(), (std::vector<std::string>{"pelvis", "torso_link"}));
  EXPECT_EQ(o.contact_mode, ContactMode::kPerContact);
  EXPECT_EQ(o.contact_threshold, 0.25);
}

TEST(FitnessOptionsTest, TauFPerTask) {
  const Config cfg =
      Config::Parse("tau_f: 0.002\ntau_f_tasks: {kick: 0.2, handoff: 0.3}\n", "<test>");
  const FitnessOptions o = FitnessOptions::FromConfig(cfg);
  cfg.CheckNoUnknownKeys();
  EXPECT_EQ(o.TauF("kick"), 0.2);
  EXPECT_EQ(o.TauF("handoff"), 0.3);
  EXPECT_EQ(o.TauF("push"), 0.002);
  EXPECT_EQ(o.TauF(""), 0.002);
  ExpectError([] { FitnessOptions::FromConfig(Config::Parse("tau_f_tasks: {kik: 0.2}\n", "f")); },
              {"f", "tau_f_tasks.kik", "not a task", "did you mean 'kick'"});
  ExpectError([] { FitnessOptions::FromConfig(Config::Parse("tau_f_tasks: {kick: 1.5}\n", "f")); },
              {"tau_f_tasks.kick"});
  // The shipped file: every task's threshold clears 0 and stays below 1.
  const FitnessOptions shipped = FitnessOptions::Load(DefaultYaml());
  for (const char* task : {"push", "kick", "handoff", "pick_place", "none"}) {
    EXPECT_GT(shipped.TauF(task), 0.0) << task;
    EXPECT_LT(shipped.TauF(task), 1.0) << task;
  }
}

TEST(FitnessOptionsTest, WorksAsASectionOfALargerFile) {
  const Config cfg = Config::Parse("fitness:\n  sigma:\n    root_pos: 0.1\nother: 1\n", "<test>");
  const FitnessOptions o = FitnessOptions::FromConfig(cfg.Section("fitness"));
  EXPECT_EQ(o.sigma_root_pos, 0.1);
  EXPECT_EQ(o.sigma_root_ori, 0.4);
}

TEST(FitnessOptionsTest, BadValuesAreErrors) {
  const auto dir = test_support::MakeTempDir("fitness_options");
  const auto write = [&](const std::string& text) {
    const auto path = dir / "f.yaml";
    std::ofstream(path) << text;
    return path.string();
  };
  ExpectError([&] { FitnessOptions::Load(write("sigma:\n  root_pos: 0.1\n  leg_joint: 0.1\n")); },
              {"f.yaml", "sigma.leg_joint", "sigma.leg_joints"});
  ExpectError([&] { FitnessOptions::Load(write("sigma:\n  root_pos: 0\n")); },
              {"f.yaml", "sigma.root_pos"});
  ExpectError([&] { FitnessOptions::Load(write("sigma:\n  root_ori: -1\n")); }, {"sigma.root_ori"});
  ExpectError([&] { FitnessOptions::Load(write("contact:\n  mode: any\n")); },
              {"contact.mode", "all_per_frame"});
  ExpectError([&] { FitnessOptions::Load(write("time_aggregation: median\n")); },
              {"time_aggregation"});
  ExpectError([&] { FitnessOptions::Load(write("key_bodies: []\n")); }, {"key_bodies"});
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dart::fitness
