// A scene that includes g1_29dof_robot.xml and adds a free box (as dart's sim scenes do): it
// loads, the box touches both hands and the floor, and the default pose comes from the numerics
// when the scene has no keyframe.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dart/robot/robot_model.h"
#include "dart/test_support/temp_dir.h"

namespace dart::robot {
namespace {

namespace fs = std::filesystem;

// Writes a scene next to nothing of ours; MuJoCo 2.2 resolves <include> relative to the scene's
// folder (an absolute path is appended to it), so the include is a relative path.
std::string WriteScene(const std::string& name, const std::string& keyframe) {
  const fs::path dir = test_support::MakeTempDir("robot_scene_test_" + name);
  const fs::path robot = fs::path(DART_SOURCE_DIR) / "configs/robots/g1_29dof_robot.xml";
  const std::string include = fs::relative(robot, dir).string();
  const fs::path file = dir / name;
  std::ofstream(file) << "<mujoco model=\"scene\">\n  <include file=\"" << include << "\"/>\n"
                      << "  <worldbody>\n    <body name=\"box\" pos=\"0.2 0 0.68\">\n"
                      << "      <freejoint name=\"box_joint\"/>\n"
                      << "      <geom name=\"box\" type=\"box\" size=\"0.08 0.215 0.08\" mass=\"1\""
                      << " contype=\"1\" conaffinity=\"3\"/>\n    </body>\n  </worldbody>\n"
                      << keyframe << "</mujoco>\n";
  return file.string();
}

int CountContacts(const mjModel* m, const mjData* d, int geom_a, int geom_b) {
  int n = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if ((con.geom1 == geom_a && con.geom2 == geom_b) ||
        (con.geom1 == geom_b && con.geom2 == geom_a)) {
      ++n;
    }
  }
  (void)m;
  return n;
}

TEST(SceneInclude, BoxBetweenTheHandsTouchesBoth) {
  const std::string key =
      "  <keyframe>\n    <key name=\"default\" qpos=\"0 0 0.7585 1 0 0 0 -0.312 0 0 0.669 -0.363 0 "
      "-0.312 0 0 0.669 -0.363 0 0 0 0 0.2 0.2 0 0.6 0 0 0 0.2 -0.2 0 0.6 0 0 0 "
      "0.2 0 0.68 1 0 0 0\"/>\n  </keyframe>\n";
  const RobotModel robot = RobotModel::Load(WriteScene("with_key.xml", key));
  const mjModel* m = robot.model();
  EXPECT_EQ(m->nq, 36 + 7);
  EXPECT_EQ(robot.joints().size(), 29);
  EXPECT_DOUBLE_EQ(robot.joints().Get("left_knee_joint").default_q, 0.669);
  const DataPtr d = robot.MakeDefaultData();
  const int box = mj_name2id(m, mjOBJ_GEOM, "box");
  EXPECT_GE(CountContacts(m, d.get(), box, robot.GeomId("left_hand_collision")), 1);
  EXPECT_GE(CountContacts(m, d.get(), box, robot.GeomId("right_hand_collision")), 1);
  // Nothing of the robot but the hands (and maybe the forearms/wrists) reaches the box.
  EXPECT_EQ(CountContacts(m, d.get(), box, robot.GeomId("torso_collision")), 0);
}

TEST(SceneInclude, WithoutKeyframeTheDefaultPoseComesFromTheNumerics) {
  const RobotModel robot = RobotModel::Load(WriteScene("no_key.xml", ""));
  EXPECT_EQ(robot.DefaultKey(), -1);
  const Eigen::VectorXd qpos = robot.DefaultQpos();
  ASSERT_EQ(qpos.size(), 43);
  EXPECT_DOUBLE_EQ(qpos[2], 0.7585);
  EXPECT_DOUBLE_EQ(qpos[3], 1.0);
  const JointTable& joints = robot.joints();
  EXPECT_DOUBLE_EQ(joints.Get("right_shoulder_roll_joint").default_q, -0.2);
  EXPECT_DOUBLE_EQ(qpos[joints.Get("left_ankle_pitch_joint").qpos_adr], -0.363);
  // The box keeps its own qpos0 (its body position).
  EXPECT_DOUBLE_EQ(qpos[36 + 2], 0.68);

  // The numerics and g1_29dof.xml's keyframe describe the same pose.
  const RobotModel full = RobotModel::Load();
  const Eigen::VectorXd key = full.DefaultQpos();
  EXPECT_LT((key - qpos.head(36)).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace dart::robot
