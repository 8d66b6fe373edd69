// The G1 model file and the joint table read from it, checked against ../shared/docs/facts.md.
#include "dart/robot/robot_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "dart/core/error.h"
#include "dart/robot/joint_table.h"
#include "dart/test_support/temp_dir.h"

namespace dart::robot {
namespace {

// facts.md, "Joint order", written out independently of CanonicalJointNames().
const std::array<const char*, 29> kFactsOrder = {
    "left_hip_pitch_joint",      "left_hip_roll_joint",        "left_hip_yaw_joint",
    "left_knee_joint",           "left_ankle_pitch_joint",     "left_ankle_roll_joint",
    "right_hip_pitch_joint",     "right_hip_roll_joint",       "right_hip_yaw_joint",
    "right_knee_joint",          "right_ankle_pitch_joint",    "right_ankle_roll_joint",
    "waist_yaw_joint",           "waist_roll_joint",           "waist_pitch_joint",
    "left_shoulder_pitch_joint", "left_shoulder_roll_joint",   "left_shoulder_yaw_joint",
    "left_elbow_joint",          "left_wrist_roll_joint",      "left_wrist_pitch_joint",
    "left_wrist_yaw_joint",      "right_shoulder_pitch_joint", "right_shoulder_roll_joint",
    "right_shoulder_yaw_joint",  "right_elbow_joint",          "right_wrist_roll_joint",
    "right_wrist_pitch_joint",   "right_wrist_yaw_joint"};

// facts.md, "Motor classes" table.
struct MotorRow {
  double armature, kp, kd, effort, velocity;
};
const std::map<std::string, MotorRow> kFactsMotors = {
    {"5020", {0.003609725, 14.25, 0.907, 25, 37}},
    {"7520-14", {0.01017752, 40.18, 2.558, 88, 32}},
    {"7520-22", {0.025101925, 99.10, 6.309, 139, 20}},
    {"4010", {0.00425, 16.78, 1.068, 5, 22}},
    {"2x5020", {0.00721945, 28.50, 1.814, 50, 37}},
};

// facts.md's "joints" column: which motor drives which joint (side prefix dropped).
std::string FactsMotorClass(const std::string& joint) {
  auto has = [&](const char* s) { return joint.find(s) != std::string::npos; };
  if (has("shoulder") || has("elbow") || has("wrist_roll")) return "5020";
  if (has("hip_pitch") || has("hip_yaw") || has("waist_yaw")) return "7520-14";
  if (has("hip_roll") || has("knee")) return "7520-22";
  if (has("wrist_pitch") || has("wrist_yaw")) return "4010";
  if (has("waist_roll") || has("waist_pitch") || has("ankle")) return "2x5020";
  return "?";
}

class RobotModelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { robot_ = new RobotModel(RobotModel::Load()); }
  static void TearDownTestSuite() {
    delete robot_;
    robot_ = nullptr;
  }
  static RobotModel* robot_;
};
RobotModel* RobotModelTest::robot_ = nullptr;

TEST_F(RobotModelTest, LoadsTheProjectModel) {
  const mjModel* m = robot_->model();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(std::filesystem::path(robot_->path()).filename(), "g1_29dof.xml");
  EXPECT_EQ(m->nq, 7 + 29);
  EXPECT_EQ(m->nv, 6 + 29);
  EXPECT_EQ(m->nu, 29);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.005);
  EXPECT_EQ(m->opt.integrator, mjINT_IMPLICIT);
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "floor"), 0);
  EXPECT_GE(m->nlight, 1);
}

TEST_F(RobotModelTest, JointsAreInTheFactsOrder) {
  const JointTable& joints = robot_->joints();
  ASSERT_EQ(joints.size(), 29);
  const mjModel* m = robot_->model();
  for (int i = 0; i < 29; ++i) {
    SCOPED_TRACE(kFactsOrder[static_cast<size_t>(i)]);
    EXPECT_EQ(joints[i].name, kFactsOrder[static_cast<size_t>(i)]);
    EXPECT_EQ(std::string(CanonicalJointNames()[static_cast<size_t>(i)]), joints[i].name);
    EXPECT_EQ(joints[i].index, i);
    // qpos right after the free joint, dofs after its 6, actuator i drives joint i.
    EXPECT_EQ(joints[i].qpos_adr, 7 + i);
    EXPECT_EQ(joints[i].dof_adr, 6 + i);
    EXPECT_EQ(joints[i].actuator_id, i);
    EXPECT_STREQ(mj_id2name(m, mjOBJ_ACTUATOR, i), kFactsOrder[static_cast<size_t>(i)]);
    EXPECT_EQ(joints.IndexOf(joints[i].name), i);
  }
}

TEST_F(RobotModelTest, JointTableMatchesFactsPerMotorClass) {
  for (const JointInfo& j : robot_->joints()) {
    SCOPED_TRACE(j.name);
    const std::string motor = FactsMotorClass(j.name);
    EXPECT_EQ(j.motor_class, motor);
    ASSERT_TRUE(kFactsMotors.count(motor));
    const MotorRow& row = kFactsMotors.at(motor);
    EXPECT_NEAR(j.armature, row.armature, 1e-9);
    EXPECT_NEAR(j.kp, row.kp, 0.005);   // facts.md rounds to 2 decimals
    EXPECT_NEAR(j.kd, row.kd, 0.0005);  // and to 3
    EXPECT_DOUBLE_EQ(j.effort, row.effort);
    EXPECT_DOUBLE_EQ(j.velocity, row.velocity);
    EXPECT_NEAR(j.ActionScale(), 0.25 * row.effort / j.kp, 1e-12);
    EXPECT_LT(j.lower, j.upper);
    // The actuator is torque-limited to +-effort.
    const mjModel* m = robot_->model();
    EXPECT_TRUE(m->actuator_ctrllimited[j.actuator_id]);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * j.actuator_id], -row.effort);
  }
}

TEST_F(RobotModelTest, JointLimitsFromTheUnitreeModel) {
  const JointTable& t = robot_->joints();
  EXPECT_DOUBLE_EQ(t.Get("left_knee_joint").lower, -0.087267);
  EXPECT_DOUBLE_EQ(t.Get("left_knee_joint").upper, 2.8798);
  EXPECT_DOUBLE_EQ(t.Get("left_hip_roll_joint").lower, -0.5236);
  EXPECT_DOUBLE_EQ(t.Get("right_hip_roll_joint").upper, 0.5236);
  EXPECT_DOUBLE_EQ(t.Get("left_shoulder_roll_joint").upper, 2.2515);
  EXPECT_DOUBLE_EQ(t.Get("right_shoulder_roll_joint").lower, -2.2515);
  EXPECT_DOUBLE_EQ(t.Get("right_wrist_yaw_joint").upper, 1.61443);
}

TEST_F(RobotModelTest, DefaultPoseIsTheKneesBentStance) {
  const JointTable& t = robot_->joints();
  for (const char* side : {"left", "right"}) {
    const std::string s(side);
    EXPECT_DOUBLE_EQ(t.Get(s + "_hip_pitch_joint").default_q, -0.312);
    EXPECT_DOUBLE_EQ(t.Get(s + "_knee_joint").default_q, 0.669);
    EXPECT_DOUBLE_EQ(t.Get(s + "_ankle_pitch_joint").default_q, -0.363);
    EXPECT_DOUBLE_EQ(t.Get(s + "_elbow_joint").default_q, 0.6);
    EXPECT_DOUBLE_EQ(t.Get(s + "_shoulder_pitch_joint").default_q, 0.2);
    EXPECT_DOUBLE_EQ(t.Get(s + "_hip_roll_joint").default_q, 0.0);
  }
  EXPECT_DOUBLE_EQ(t.Get("left_shoulder_roll_joint").default_q, 0.2);
  EXPECT_DOUBLE_EQ(t.Get("right_shoulder_roll_joint").default_q, -0.2);
  EXPECT_DOUBLE_EQ(t.Get("waist_pitch_joint").default_q, 0.0);
  // Every default lies inside its joint range.
  for (const JointInfo& j : t) {
    EXPECT_GE(j.default_q, j.lower) << j.name;
    EXPECT_LE(j.default_q, j.upper) << j.name;
  }
}

TEST_F(RobotModelTest, TotalMassIsTheSumOfTheReferenceInertials) {
  // facts.md: about 33.3 kg; the Unitree MJCF inertials sum to 33.341 kg.
  EXPECT_NEAR(robot_->TotalMass(), 33.341, 0.002);
}

TEST_F(RobotModelTest, SolesTouchTheFloorInTheDefaultPose) {
  const mjModel* m = robot_->model();
  const DataPtr d = robot_->MakeDefaultData();
  for (int site : {robot_->sites().left_foot, robot_->sites().right_foot}) {
    EXPECT_NEAR(d->site_xpos[3 * site + 2], 0.0, 0.005) << mj_id2name(m, mjOBJ_SITE, site);
  }
  for (const char* name : {"left_foot_collision", "right_foot_collision"}) {
    const int g = robot_->GeomId(name);
    ASSERT_EQ(m->geom_type[g], mjGEOM_BOX);
    // Lowest corner of the sole box and its highest bottom corner: both at the floor (flat).
    double lowest = 1e9, highest = -1e9;
    for (int c = 0; c < 4; ++c) {
      const double local[3] = {(c & 1 ? 1 : -1) * m->geom_size[3 * g],
                               (c & 2 ? 1 : -1) * m->geom_size[3 * g + 1],
                               -m->geom_size[3 * g + 2]};
      double z = d->geom_xpos[3 * g + 2];
      for (int k = 0; k < 3; ++k) z += d->geom_xmat[9 * g + 6 + k] * local[k];
      lowest = std::min(lowest, z);
      highest = std::max(highest, z);
    }
    EXPECT_NEAR(lowest, 0.0, 0.005) << name;
    EXPECT_NEAR(highest, 0.0, 0.005) << name;
  }
  // Pelvis well above the feet, palms in front of the body at about hip height.
  EXPECT_NEAR(d->xpos[3 * robot_->bodies().pelvis + 2], 0.7585, 1e-9);
  EXPECT_GT(d->site_xpos[3 * robot_->sites().left_palm + 2], 0.5);
  EXPECT_GT(d->site_xpos[3 * robot_->sites().left_palm + 1], 0.1);
  EXPECT_LT(d->site_xpos[3 * robot_->sites().right_palm + 1], -0.1);
}

TEST_F(RobotModelTest, CollisionGeomsCoverTheBody) {
  const mjModel* m = robot_->model();
  // Every body that touches the world or a box has at least one collision geom.
  for (const char* body :
       {"pelvis", "torso_link", "left_hip_roll_link", "left_hip_yaw_link", "left_knee_link",
        "left_ankle_roll_link", "right_hip_yaw_link", "right_knee_link", "right_ankle_roll_link",
        "left_shoulder_yaw_link", "left_elbow_link", "left_wrist_pitch_link", "left_wrist_yaw_link",
        "right_shoulder_yaw_link", "right_elbow_link", "right_wrist_pitch_link",
        "right_wrist_yaw_link"}) {
    const int b = robot_->BodyId(body);
    int count = 0;
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] == b && (m->geom_contype[g] || m->geom_conaffinity[g])) ++count;
    }
    EXPECT_GE(count, 1) << body;
  }
  EXPECT_EQ(m->geom_bodyid[robot_->GeomId("head_collision")], robot_->bodies().torso);
  // Hands and feet: full friction cones with torsion, grippy hands.
  for (const char* name : {"left_hand_collision", "right_hand_collision", "left_foot_collision",
                           "right_foot_collision"}) {
    const int g = robot_->GeomId(name);
    EXPECT_GE(m->geom_condim[g], 4) << name;
    EXPECT_GE(m->geom_friction[3 * g], 1.0) << name;
  }
  EXPECT_GE(m->geom_friction[3 * robot_->GeomId("left_hand_collision")], 1.5);
}

TEST_F(RobotModelTest, ContactBitsGiveFloorAndObjectContactsButNoSelfCollision) {
  const mjModel* m = robot_->model();
  auto collide = [](int type_a, int aff_a, int type_b, int aff_b) {
    return (type_a & aff_b) != 0 || (type_b & aff_a) != 0;
  };
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  const int kObjectType = 1, kObjectAffinity = 3;  // documented in the model header
  int robot_geoms = 0;
  for (int a = 0; a < m->ngeom; ++a) {
    if (m->geom_bodyid[a] == 0) continue;
    ++robot_geoms;
    EXPECT_TRUE(collide(m->geom_contype[a], m->geom_conaffinity[a], m->geom_contype[floor],
                        m->geom_conaffinity[floor]))
        << mj_id2name(m, mjOBJ_GEOM, a);
    EXPECT_TRUE(collide(m->geom_contype[a], m->geom_conaffinity[a], kObjectType, kObjectAffinity));
    for (int b = a + 1; b < m->ngeom; ++b) {
      if (m->geom_bodyid[b] == 0) continue;
      EXPECT_FALSE(collide(m->geom_contype[a], m->geom_conaffinity[a], m->geom_contype[b],
                           m->geom_conaffinity[b]))
          << mj_id2name(m, mjOBJ_GEOM, a) << " / " << mj_id2name(m, mjOBJ_GEOM, b);
    }
  }
  EXPECT_GE(robot_geoms, 25);
  // An object collides with the floor too.
  EXPECT_TRUE(
      collide(kObjectType, kObjectAffinity, m->geom_contype[floor], m->geom_conaffinity[floor]));
}

TEST_F(RobotModelTest, SitesAndBodiesResolve) {
  const mjModel* m = robot_->model();
  EXPECT_EQ(m->site_bodyid[robot_->sites().imu_pelvis], robot_->bodies().pelvis);
  EXPECT_EQ(m->site_bodyid[robot_->sites().imu_torso], robot_->bodies().torso);
  EXPECT_EQ(m->site_bodyid[robot_->sites().left_palm], robot_->bodies().left_hand);
  EXPECT_EQ(m->site_bodyid[robot_->sites().right_foot], robot_->bodies().right_foot);
  for (std::string_view name : TrackedBodyNames()) {
    EXPECT_GE(mj_name2id(m, mjOBJ_BODY, std::string(name).c_str()), 1) << name;
  }
}

TEST_F(RobotModelTest, UnknownNamesSuggestTheNearest) {
  try {
    robot_->joints().IndexOf("left_knee_jiont");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left_knee_joint"), std::string::npos) << e.what();
  }
  EXPECT_THROW(robot_->BodyId("torso"), Error);
  EXPECT_FALSE(robot_->joints().Find("nope").has_value());
}

TEST(RobotModelLoad, MissingFileNamesTheFile) {
  try {
    RobotModel::Load("/nonexistent/g1_missing.xml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/g1_missing.xml"), std::string::npos);
  }
}

TEST(RobotModelLoad, BrokenXmlQuotesMuJoCoAndTheFile) {
  const auto dir = test_support::MakeTempDir("robot_test_broken");
  const auto file = dir / "broken.xml";
  std::ofstream(file) << "<mujoco><worldbody><body name=\"a\"><geom type=\"sphere\" size=\"x\"/>"
                         "</body></worldbody></mujoco>\n";
  try {
    RobotModel::Load(file.string());
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("MuJoCo"), std::string::npos) << what;
  }
}

TEST(RobotModelLoad, ModelWithoutTheG1ActuatorsIsRejected) {
  const auto dir = test_support::MakeTempDir("robot_test_small");
  const auto file = dir / "small.xml";
  std::ofstream(file) << "<mujoco><worldbody><body name=\"a\"><freejoint/>"
                         "<geom type=\"sphere\" size=\"0.1\"/></body></worldbody></mujoco>\n";
  try {
    RobotModel::Load(file.string());
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("29 actuators"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace dart::robot
