// The joint table as text (for `dart robot info` and docs/robot.md) and as JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dart/robot/robot_model.h"

namespace dart::robot {

// A Markdown table, one row per joint, preceded by the model path and total mass.
std::string JointTableText(const RobotModel& robot);
nlohmann::json JointTableJson(const RobotModel& robot);

}  // namespace dart::robot
