// Our MJCF against Unitree's URDF (../shared/reference/g1), through the library and through the
// real `dart robot check` binary when it is built.
#include "dart/robot/urdf_compare.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "dart/core/error.h"
#include "dart/robot/robot_model.h"
#include "dart/test_support/skip.h"
#include "dart/test_support/temp_dir.h"

namespace dart::robot {
namespace {

namespace fs = std::filesystem;

const std::string kUrdf =
    std::string(DART_SHARED_DIR) + "/reference/g1/unitree_g1_29dof_rev_1_0.urdf";
const std::string kModel = std::string(DART_SOURCE_DIR) + "/configs/robots/g1_29dof.xml";

const ItemReport* FindItem(const std::vector<ItemReport>& items, const std::string& name) {
  for (const ItemReport& item : items) {
    if (item.name == name) return &item;
  }
  return nullptr;
}

std::string ReadFile(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A copy of our model (g1_29dof.xml and the g1_29dof_robot.xml it includes) with one string of
// the robot file replaced, in a temporary folder; returns the copy of g1_29dof.xml.
std::string PerturbedModel(const std::string& tag, const std::string& from, const std::string& to) {
  const fs::path robots = fs::path(DART_SOURCE_DIR) / "configs/robots";
  std::string text = ReadFile(robots / "g1_29dof_robot.xml");
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  // One folder per test and process: ctest may run the tests of this file in parallel.
  const fs::path dir = test_support::MakeTempDir("robot_urdf_test_" + tag);
  std::ofstream(dir / "g1_29dof_robot.xml") << text;
  std::ofstream(dir / "g1_29dof.xml") << ReadFile(robots / "g1_29dof.xml");
  return (dir / "g1_29dof.xml").string();
}

struct RunResult {
  int exit_code = -1;
  std::string output;
};

RunResult RunCommand(const std::string& command) {
  RunResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof(buf), pipe)) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(UrdfCompare, ModelAgreesWithUnitreeUrdf) {
  ASSERT_TRUE(fs::exists(kUrdf)) << kUrdf;
  const RobotModel robot = RobotModel::Load(kModel);
  const UrdfComparison result = CompareWithUrdf(robot, kUrdf);
  EXPECT_TRUE(result.Agrees()) << result.ToTable();
  EXPECT_EQ(result.mismatches, 0);

  // Every actuated joint was compared field by field.
  for (const JointInfo& j : robot.joints()) {
    const ItemReport* item = FindItem(result.joints, j.name);
    ASSERT_NE(item, nullptr) << j.name;
    std::set<std::string> fields;
    for (const FieldCheck& c : item->checks) fields.insert(c.field);
    for (const char* f :
         {"axis", "origin_pos", "origin_rot", "lower", "upper", "effort", "velocity"}) {
      EXPECT_TRUE(fields.count(f)) << j.name << " lacks " << f;
    }
  }
  // The declared deviations are exactly effort and velocity of the six 2x5020 joints.
  EXPECT_EQ(result.declared, 12);
  for (const char* name : {"left_ankle_pitch_joint", "right_ankle_roll_joint", "waist_roll_joint",
                           "waist_pitch_joint"}) {
    const ItemReport* item = FindItem(result.joints, name);
    ASSERT_NE(item, nullptr);
    EXPECT_EQ(item->status, CheckStatus::kDeclared) << name;
  }
  EXPECT_EQ(FindItem(result.joints, "left_knee_joint")->status, CheckStatus::kOk);

  // Fixed URDF links are merged into the body that carries them.
  const std::map<std::string, std::string> merged = {{"head_link", "torso_link"},
                                                     {"logo_link", "torso_link"},
                                                     {"left_rubber_hand", "left_wrist_yaw_link"},
                                                     {"right_rubber_hand", "right_wrist_yaw_link"},
                                                     {"pelvis_contour_link", "pelvis"},
                                                     {"imu_in_torso", "torso_link"},
                                                     {"imu_in_pelvis", "pelvis"},
                                                     {"d435_link", "torso_link"},
                                                     {"mid360_link", "torso_link"}};
  for (const auto& [link, body] : merged) {
    const ItemReport* item = FindItem(result.links, link);
    ASSERT_NE(item, nullptr) << link;
    EXPECT_EQ(item->status, CheckStatus::kMerged) << link;
    EXPECT_NE(item->note.find("merged into " + body), std::string::npos) << item->note;
  }
  EXPECT_EQ(result.merged, static_cast<int>(merged.size()));
  // The IMU sites were checked against the URDF frames.
  const ItemReport* imu = FindItem(result.links, "imu_in_torso");
  ASSERT_EQ(imu->checks.size(), 1u);
  EXPECT_EQ(imu->checks[0].field, "site_pos");
  // The torso's composite (torso + head + logo) was compared: 6.78 + 1.036 + 0.001 kg.
  const ItemReport* torso = FindItem(result.links, "torso_link");
  ASSERT_NE(torso, nullptr);
  EXPECT_EQ(torso->status, CheckStatus::kOk);
  EXPECT_NE(torso->note.find("head_link"), std::string::npos);
  EXPECT_EQ(torso->checks.at(0).field, "mass");
  EXPECT_EQ(torso->checks.at(0).urdf, "7.817");

  const nlohmann::json j = result.ToJson();
  EXPECT_TRUE(j["agrees"].get<bool>());
  EXPECT_EQ(j["joints"].size(), result.joints.size());
}

TEST(UrdfCompare, DetectsAChangedJointLimitAndMass) {
  const RobotModel robot = RobotModel::Load(
      PerturbedModel("knee",
                     "<joint name=\"left_knee_joint\" class=\"m7520_22\" axis=\"0 1 0\" "
                     "range=\"-0.087267 2.8798\"/>",
                     "<joint name=\"left_knee_joint\" class=\"m7520_22\" axis=\"0 1 0\" "
                     "range=\"-0.087267 2.8\"/>"));
  const UrdfComparison result = CompareWithUrdf(robot, kUrdf);
  EXPECT_FALSE(result.Agrees());
  EXPECT_EQ(result.mismatches, 1) << result.ToTable();
  const ItemReport* knee = FindItem(result.joints, "left_knee_joint");
  ASSERT_NE(knee, nullptr);
  EXPECT_EQ(knee->status, CheckStatus::kMismatch);
  EXPECT_NE(result.ToTable().find("upper: urdf 2.8798 model 2.8"), std::string::npos)
      << result.ToTable();

  const RobotModel heavy =
      RobotModel::Load(PerturbedModel("mass", "mass=\"1.932\"", "mass=\"1.95\""));
  const UrdfComparison heavy_result = CompareWithUrdf(heavy, kUrdf);
  EXPECT_EQ(heavy_result.mismatches, 1) << heavy_result.ToTable();
  EXPECT_EQ(FindItem(heavy_result.links, "left_knee_link")->status, CheckStatus::kMismatch);
}

TEST(UrdfCompare, MissingUrdfNamesTheFile) {
  const RobotModel robot = RobotModel::Load(kModel);
  try {
    CompareWithUrdf(robot, "/nonexistent/g1.urdf");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/g1.urdf"), std::string::npos);
  }
}

// The real `dart` program, if this build made it (it links every library, so a test build of
// dart::robot alone may not have it).
TEST(UrdfCompare, DartRobotCheckBinary) {
  const fs::path dart = fs::path(DART_BINARY_DIR) / "bin" / "dart";
  if (!fs::exists(dart)) DART_SKIP(dart << " is not built");
  const RunResult ok =
      RunCommand(dart.string() + " robot check --urdf " + kUrdf + " --model " + kModel + " --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const nlohmann::json j = nlohmann::json::parse(ok.output);
  EXPECT_TRUE(j["agrees"].get<bool>());
  EXPECT_EQ(j["mismatches"].get<int>(), 0);

  const RunResult table = RunCommand(dart.string() + " robot check --urdf " + kUrdf);
  EXPECT_EQ(table.exit_code, 0) << table.output;
  EXPECT_NE(table.output.find("agrees within tolerance"), std::string::npos) << table.output;

  const std::string bad =
      PerturbedModel("binary", "range=\"-2.618 2.618\"", "range=\"-2.6 2.618\"");
  const RunResult fail =
      RunCommand(dart.string() + " robot check --urdf " + kUrdf + " --model " + bad);
  EXPECT_EQ(fail.exit_code, 1) << fail.output;
  EXPECT_NE(fail.output.find("1 mismatches"), std::string::npos) << fail.output;

  const RunResult info = RunCommand(dart.string() + " robot info --json");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_EQ(nlohmann::json::parse(info.output)["joints"].size(), 29u);
}

}  // namespace
}  // namespace dart::robot
