#include "dart/fitness/fitness_result.h"

#include <gtest/gtest.h>

#include "dart/fitness/fitness_function.h"
#include "fitness_test_util.h"

namespace dart::fitness {
namespace {

using testing::Demo;
using testing::ExpectError;
using testing::Robot;

// A result with every field away from its default: a gated, perturbed rollout.
FitnessResult Sample() {
  motion::Clip rollout = motion::SliceFrames(Demo(), 0, 250);
  rollout.root_pos.col(0).array() += 0.02;
  rollout.joint_pos.col(0).array() += 0.03;
  motion::ComputeForwardKinematics(Robot().model(), rollout);
  rollout.object_pos.col(2).array() += 0.1;
  rollout.contact_names = {"left_hand_box", "right_hand_box"};
  rollout.contacts = motion::RowMatrix::Ones(rollout.frames(), 2);
  rollout.contacts.block(120, 1, 30, 1).setZero();
  FitnessInputs in;
  in.reference = &Demo();
  in.rollout = &rollout;
  in.contacts = ContactExpectation::Always({"left_hand_box", "right_hand_box"}, Demo().frames());
  in.fell = true;
  in.termination_reason = "anchor_z_error";
  return FitnessFunction({}, Robot().model()).Evaluate(in);
}

void ExpectKernelEq(const KernelTerm& a, const KernelTerm& b) {
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.sigma, b.sigma);
  EXPECT_EQ(a.mean_sq_error, b.mean_sq_error);
  EXPECT_EQ(a.rms_error, b.rms_error);
  EXPECT_EQ(a.max_error, b.max_error);
  EXPECT_EQ(a.applicable, b.applicable);
}

TEST(FitnessResultTest, JsonRoundTripKeepsEveryField) {
  const FitnessResult r = Sample();
  EXPECT_EQ(r.gate, 0.0);
  EXPECT_EQ(r.frames_used, 250);
  EXPECT_LT(r.root_pos.value, 1.0);
  EXPECT_LT(r.leg.value, 1.0);
  EXPECT_LT(r.obj.value, 1.0);
  // 30 frames without the right hand; the two at the gap's edges are within contact.slack_frames
  // (1) of a made frame.
  EXPECT_NEAR(r.contact.value, 222.0 / 250.0, 1e-12);

  const nlohmann::json j = ToJson(r);
  // Through text, as it travels.
  const FitnessResult back = FitnessResultFromJson(nlohmann::json::parse(j.dump()));
  EXPECT_EQ(back.fitness, r.fitness);
  EXPECT_EQ(back.product, r.product);
  EXPECT_EQ(back.gate, r.gate);
  EXPECT_EQ(back.gate_reason, r.gate_reason);
  EXPECT_EQ(back.frames_used, r.frames_used);
  EXPECT_EQ(back.reference_frames, r.reference_frames);
  EXPECT_EQ(back.fps, r.fps);
  ExpectKernelEq(back.pos, r.pos);
  ExpectKernelEq(back.vel, r.vel);
  ExpectKernelEq(back.root_pos, r.root_pos);
  ExpectKernelEq(back.root_ori, r.root_ori);
  ExpectKernelEq(back.leg, r.leg);
  ExpectKernelEq(back.obj, r.obj);
  EXPECT_EQ(back.contact.value, r.contact.value);
  EXPECT_EQ(back.contact.mode, r.contact.mode);
  EXPECT_EQ(back.contact.expected_frames, r.contact.expected_frames);
  EXPECT_EQ(back.contact.satisfied_frames, r.contact.satisfied_frames);
  EXPECT_EQ(back.contact.expected_pairs, r.contact.expected_pairs);
  EXPECT_EQ(back.contact.satisfied_pairs, r.contact.satisfied_pairs);
  EXPECT_EQ(back.contact.applicable, r.contact.applicable);
  ASSERT_EQ(back.contact.per_contact.size(), 2u);
  EXPECT_EQ(back.contact.per_contact[1].name, "right_hand_box");
  EXPECT_EQ(back.contact.per_contact[1].made_frames, 222);
  EXPECT_EQ(ToJson(back), j);
}

TEST(FitnessResultTest, JsonLayout) {
  const nlohmann::json j = ToJson(Sample());
  for (const char* key :
       {"fitness", "product", "gate", "gate_reason", "frames_used", "reference_frames", "fps"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  ASSERT_TRUE(j.contains("terms"));
  EXPECT_EQ(j["terms"].size(), kTermNames.size());
  for (std::string_view name : kTermNames) {
    const auto& t = j["terms"][std::string(name)];
    EXPECT_TRUE(t["value"].is_number()) << name;
    EXPECT_TRUE(t["applicable"].is_boolean()) << name;
  }
  EXPECT_EQ(j["terms"]["leg"]["sigma"], 0.04);
  EXPECT_EQ(j["gate_reason"],
            "fall: anchor_z_error; early_termination: the rollout has 250 of "
            "the reference's 325 frames");
  EXPECT_EQ(j["terms"]["contact"]["per_contact"][0]["name"], "left_hand_box");
}

TEST(FitnessResultTest, BadJsonIsAClearError) {
  nlohmann::json j = ToJson(Sample());
  j["terms"].erase("root_ori");
  ExpectError([&] { FitnessResultFromJson(j); }, {"missing key 'terms.root_ori'"});
  j = ToJson(Sample());
  j["terms"]["leg"]["value"] = "high";
  ExpectError([&] { FitnessResultFromJson(j); }, {"'terms.leg.value' must be a number"});
  j = ToJson(Sample());
  j["terms"]["contact"]["per_contact"][1].erase("made_frames");
  ExpectError([&] { FitnessResultFromJson(j); },
              {"missing key 'terms.contact.per_contact[1].made_frames'"});
  ExpectError([&] { FitnessResultFromJson(nlohmann::json::array()); }, {"not an object"});
}

}  // namespace
}  // namespace dart::fitness
