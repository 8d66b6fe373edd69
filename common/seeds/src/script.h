// What a seed script works with (private to the library): the context (task, robot, options,
// the default pose's geometry, the box, the goal), the channels it authors (crouch, hands, box
// path), the CoM path it may read, and the helpers the scripts share. The scripts themselves are
// in scripts/, one file per task, chosen through the registry (dart/seeds/seed_scripts.h).
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <string>

#include "dart/balance/preview_controller.h"
#include "dart/kinematics/whole_body_ik.h"
#include "dart/robot/robot_model.h"
#include "dart/seeds/seed_options.h"
#include "dart/seeds/seed_scripts.h"
#include "dart/tasks/task.h"
#include "gait.h"
#include "keyframes.h"

namespace dart::seeds {

// What the script says about the box and the hands, per time, given the total CoM path.
struct Channels {
  Keys<double> crouch{0.0};  // m, CoM lowered
  Keys<double> engage{0.0};  // 0: hands free, 1: hands on the box
  Keys<double> lean{0.0};    // m, ZMP reference moved forward (towards the toes)
  Keys<double> hinge{0.0};   // rad, pelvis pitched forward (bending from the hips)
  // Box centre and yaw at time t (frame index k for the CoM path).
  std::function<Eigen::Vector3d(double t, int k)> box_pos;
  double box_yaw = 0.0;
  // Palm points in the box frame (x along the heading, z up, from the centre).
  Eigen::Vector3d palm_on_box[2];
  // The faces' outward normals there (box frame): the palms come in and leave along them.
  Eigen::Vector3d palm_normal[2] = {Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()};
  // Airborne: the box's weight is on the hands at time t.
  std::function<bool(double t)> carried = [](double) { return false; };
  // 0..1: how much of the box's weight the robot's CoM balances (ramped over lift and lower).
  Keys<double> load{0.0};
};

// The default pose's geometry.
struct Nominal {
  Eigen::VectorXd q0;
  Eigen::Vector3d com;
  Eigen::Vector2d com_offset;   // CoM xy - feet middle xy
  Eigen::Vector3d palm_rel[2];  // palm - CoM (xy), palm z absolute
  Eigen::Vector3d pelvis_rel;   // pelvis - CoM (xy), pelvis z absolute
  double sole_z = 0, width = 0;
  Eigen::Quaterniond sole_q[2];
  Eigen::Quaterniond palm_q[2];
  double robot_mass = 0;
};

Nominal MakeNominal(const robot::RobotModel& robot, const kinematics::WholeBodyIk& ik,
                    const GaitOptions& gait);

struct Authored {
  std::optional<Gait> gait;
  Channels ch;
  double duration = 0;
};

// The context shared by the task scripts.
struct ScriptContext {
  const tasks::Task& task;
  const robot::RobotModel& robot;
  const SeedOptions& o;
  const Nominal& nominal;
  tasks::BoxSpec box;
  Eigen::VectorXd goal;
  // Hand-off: correction of the presenting position (world xy) from the previous solve.
  Eigen::Vector2d present_correction = Eigen::Vector2d::Zero();
};

// The total CoM path of a gait (preview control); filled by Synthesize before the box path is
// queried.
struct ComPath {
  balance::Trajectory2 pos;
  Eigen::Vector2d At(int k) const {
    k = std::clamp(k, 0, static_cast<int>(pos.rows()) - 1);
    return pos.row(k).transpose();
  }
};

// A gait for the script, its initial feet saved.
Gait NewGait(const ScriptContext& c, const Eigen::Vector2d& centre, double yaw);
// Half the box's height.
double HalfZ(const ScriptContext& c);
// Bending over the box: the CoM lowered, the ZMP leaning towards the toes and the pelvis
// pitched forward blend together to these values over [t, t + d].
void BendTo(Channels& ch, double t, double d, double crouch, double lean, double hinge);
// The palms on the box's side faces at the grasp height.
void GraspPalms(const ScriptContext& c, Channels& ch);

// The opening of the scripts that pick the box up from the floor (pick-and-place, hand-off):
// the robot at the origin facing +x, the box `reach + approach` ahead; stand, approach, reach,
// grip. Returns the box's floor position (xy) and the reach and lift start times.
struct PickUp {
  Eigen::Vector2d box;
  double t_reach = 0, t_lift = 0;
};
PickUp BeginPickUp(const ScriptContext& c, Authored& a);

// The registry's entries, one per file in scripts/.
SeedScript PushSeedScript();
SeedScript KickSeedScript();
SeedScript HandoffSeedScript();
SeedScript PickPlaceSeedScript();

}  // namespace dart::seeds
