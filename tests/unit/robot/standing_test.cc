// A PD hold of the default pose at high leg gains stands for a second: the soles are flat on the
// floor, carry the weight, and nothing else touches the ground.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "dart/robot/robot_model.h"

namespace dart::robot {
namespace {

struct StandResult {
  double min_pelvis_z = 1e9, max_pelvis_z = -1e9;
  double max_tilt = 0.0;                      // rad, angle of the pelvis z axis from vertical
  std::map<std::string, int> floor_contacts;  // geom name -> contacts with the floor, at the end
  double foot_drift = 0.0;                    // m, horizontal motion of the left sole site
};

StandResult HoldDefaultPose(const RobotModel& robot, double seconds) {
  const mjModel* m = robot.model();
  DataPtr d = robot.MakeDefaultData();
  const JointTable& joints = robot.joints();
  const int pelvis = robot.bodies().pelvis;
  const int left_sole = robot.sites().left_foot;
  const double x0 = d->site_xpos[3 * left_sole], y0 = d->site_xpos[3 * left_sole + 1];
  StandResult r;
  const int steps = static_cast<int>(std::lround(seconds / m->opt.timestep));
  for (int step = 0; step < steps; ++step) {
    for (const JointInfo& j : joints) {
      const bool arm = j.index >= 15;
      // Legs and waist 300 N m/rad (facts.md: a PD stand needs >= 300). The damping is explicit
      // here, so kd dt / inertia must stay below ~2: the ankle's reflected inertia is ~0.01
      // kg m^2 (kd 10 diverges within 0.2 s), the wrist's ~0.005.
      const double kp = arm ? 100.0 : 300.0;
      const double kd = arm ? 0.5 : 2.0;
      const double q = d->qpos[j.qpos_adr], qd = d->qvel[j.dof_adr];
      d->ctrl[j.actuator_id] = kp * (j.default_q - q) - kd * qd;  // clamped to +-effort by MuJoCo
    }
    mj_step(m, d.get());
    const double z = d->xpos[3 * pelvis + 2];
    r.min_pelvis_z = std::min(r.min_pelvis_z, z);
    r.max_pelvis_z = std::max(r.max_pelvis_z, z);
    r.max_tilt = std::max(r.max_tilt, std::acos(std::clamp(d->xmat[9 * pelvis + 8], -1.0, 1.0)));
  }
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int other = con.geom1 == floor ? con.geom2 : con.geom2 == floor ? con.geom1 : -1;
    if (other >= 0) ++r.floor_contacts[mj_id2name(m, mjOBJ_GEOM, other)];
  }
  r.foot_drift = std::hypot(d->site_xpos[3 * left_sole] - x0, d->site_xpos[3 * left_sole + 1] - y0);
  return r;
}

TEST(Standing, PdHoldAtHighGainsStaysUprightForOneSecond) {
  const RobotModel robot = RobotModel::Load();
  const DataPtr start = robot.MakeDefaultData();
  const double z0 = start->xpos[3 * robot.bodies().pelvis + 2];
  StandResult r = HoldDefaultPose(robot, 1.0);
  EXPECT_GT(r.min_pelvis_z, z0 - 0.05);
  EXPECT_LT(r.max_pelvis_z, z0 + 0.05);
  EXPECT_LT(r.max_tilt, 0.1);
  EXPECT_LT(r.foot_drift, 0.01);
  // Flat feet: each sole box touches with several corners (box-plane contacts), and only the
  // soles touch the floor.
  EXPECT_GE(r.floor_contacts["left_foot_collision"], 3);
  EXPECT_GE(r.floor_contacts["right_foot_collision"], 3);
  for (const auto& [geom, count] : r.floor_contacts) {
    EXPECT_TRUE(geom == "left_foot_collision" || geom == "right_foot_collision")
        << geom << " touches the floor (" << count << " contacts)";
  }
  std::printf("pelvis z %.4f .. %.4f (start %.4f), max tilt %.4f rad, foot drift %.4f m\n",
              r.min_pelvis_z, r.max_pelvis_z, z0, r.max_tilt, r.foot_drift);
}

}  // namespace
}  // namespace dart::robot
