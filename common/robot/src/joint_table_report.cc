#include "dart/robot/joint_table_report.h"

#include <fmt/format.h>

namespace dart::robot {

std::string JointTableText(const RobotModel& robot) {
  const mjModel* m = robot.model();
  std::string s = fmt::format(
      "model {}: {} joints, {} actuators, total mass {:.4f} kg, timestep {} s\n"
      "gains: kp = armature w^2, kd = 2 zeta armature w, w = 2 pi {} Hz, zeta {}; "
      "action scale = {} effort / kp\n\n",
      robot.path(), robot.joints().size(), m->nu, robot.TotalMass(), m->opt.timestep,
      kNaturalFrequencyHz, kDampingRatio, kActionScaleFactor);
  s += "| # | joint | motor | lower | upper | effort | vel | armature | kp | kd | default | scale "
       "|\n";
  s += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const JointInfo& j : robot.joints()) {
    s += fmt::format(
        "| {} | {} | {} | {:.4f} | {:.4f} | {:g} | {:g} | {:.9g} | {:.2f} | {:.3f} | {:.3f} | "
        "{:.4f} |\n",
        j.index, j.name, j.motor_class, j.lower, j.upper, j.effort, j.velocity, j.armature, j.kp,
        j.kd, j.default_q, j.ActionScale());
  }
  return s;
}

nlohmann::json JointTableJson(const RobotModel& robot) {
  nlohmann::json joints = nlohmann::json::array();
  for (const JointInfo& j : robot.joints()) {
    joints.push_back({{"index", j.index},
                      {"name", j.name},
                      {"motor_class", j.motor_class},
                      {"qpos_adr", j.qpos_adr},
                      {"dof_adr", j.dof_adr},
                      {"actuator_id", j.actuator_id},
                      {"lower", j.lower},
                      {"upper", j.upper},
                      {"effort", j.effort},
                      {"velocity", j.velocity},
                      {"armature", j.armature},
                      {"kp", j.kp},
                      {"kd", j.kd},
                      {"default_q", j.default_q},
                      {"action_scale", j.ActionScale()}});
  }
  return {{"model", robot.path()},
          {"total_mass", robot.TotalMass()},
          {"timestep", robot.model()->opt.timestep},
          {"joints", joints}};
}

}  // namespace dart::robot
